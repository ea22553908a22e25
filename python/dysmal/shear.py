"""The shear study from Python: the `shear` program's own run (docs/shear.md), in this process.

    import dysmal.shear
    dysmal.shear.run("examples/shear_small.json", out="out/small", threads=2)

Its outputs are the program's, byte for byte, at the same thread count (the same code runs:
studies/shear/ShearRun.cc). Returns the program's exit status: 0 when the run finished, 75 when
SIGTERM or SIGINT stopped it at a checkpoint (resume with resume=DIR). A bad pipeline raises
dysmal.ConfigError naming the JSON path; a blow-up raises FloatingPointError after the last
good state is written, as the program does.
"""
import os

from . import _dysmal

__all__ = ["run", "STOPPED"]

STOPPED = 75  # the polite stop's status: a checkpoint was written, resume=DIR continues


def run(config=None, out=None, threads=None, overwrite=False, sets=(), resume=None, relax_only=False,
        check=False, allow_other_build=False):
    """Runs the shear study of a pipeline file, as `shear --config CONFIG --out OUT ...` does.

    config: the pipeline file (None: the program's default scene); out: the output folder
    (overrides output.dir); threads: worker threads (None: as the pipeline says); overwrite:
    write into a non-empty folder, removing the previous run's outputs; sets: ["key.path=value",
    ...] overrides (--set); resume: continue the run in this folder from its checkpoint (without
    config); relax_only: relax the foam, write relaxed_state.json, stop; check: validate and
    print the resolved pipeline only; allow_other_build: with resume, go on even when a build of
    other sources wrote the checkpoint (--allow-other-build)."""
    if resume is not None and config is not None:
        raise ValueError("resume continues a run with its own pipeline: give config or resume, not both")
    if allow_other_build and resume is None:
        raise ValueError("allow_other_build is for a run being resumed (resume=FOLDER)")
    if threads is not None and int(threads) < 1:
        raise ValueError(f"threads: expected a thread count >= 1, got {threads}")
    return _dysmal.shear_run(os.fspath(config) if config else "", os.fspath(out) if out else "",
                             os.fspath(resume) if resume else "", int(threads or 0), bool(overwrite),
                             bool(relax_only), [str(s) for s in sets], bool(check),
                             bool(allow_other_build))
