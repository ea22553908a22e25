"""Made-up engine CSV files for the script checks (tests/*_check.py): a comment line as the engine
writes it, the header, then the rows."""


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write("# dysmal test pipeline_hash=0\n" + ",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(x) for x in r) + "\n")
