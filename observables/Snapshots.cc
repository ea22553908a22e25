// VTK PolyData snapshots (.vtp, ASCII, written here with no VTK dependency): bubbles as
// polygons with per-bubble data, walls as lines, and a .pvd index so ParaView plays them in time.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

namespace dysmal {

std::string vtp_text(const State& s) {
  const std::size_t n = s.node_count(), nw = s.walls.size();
  std::string out;
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  out += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
                     n + 2 * nw, nw, s.bubble_count());
  out += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += fmt::format("{:.9g} {:.9g} 0\n", s.nodes.x[i], s.nodes.y[i]);
  const double lx = s.box.periodic_x ? s.box.length_x : 0;
  for (const auto& w : s.walls) out += fmt::format("0 {:.9g} 0\n{:.9g} {:.9g} 0\n", w.y, lx, w.y);
  out += "</DataArray>\n</Points>\n";
  out += "<PointData Vectors=\"velocity\">\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += fmt::format("{:.6g} {:.6g} 0\n", s.nodes.vx[i], s.nodes.vy[i]);
  for (const auto& w : s.walls) out += fmt::format("{0:.6g} {1:.6g} 0\n{0:.6g} {1:.6g} 0\n", w.velocity_x, w.velocity_y);
  out += "</DataArray>\n</PointData>\n";
  // Cell data: lines (walls) come before polys (bubbles) in VTK's cell order.
  std::vector<ShapeEllipse> e;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) e.push_back(bubble_ellipse(s, int(b)));
  auto cell_array = [&](const char* name, auto wall_value, auto bubble_value) {
    out += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">\n", name);
    for (std::size_t w = 0; w < nw; ++w) out += fmt::format("{:.9g}\n", wall_value(w));
    for (std::size_t b = 0; b < s.bubble_count(); ++b) out += fmt::format("{:.9g}\n", bubble_value(b));
    out += "</DataArray>\n";
  };
  out += "<CellData Scalars=\"deformation\">\n";
  cell_array("bubble", [](std::size_t) { return -1.0; }, [](std::size_t b) { return double(b); });
  cell_array("area", [](std::size_t) { return 0.0; }, [&](std::size_t b) { return e[b].area; });
  cell_array("pressure", [](std::size_t) { return 0.0; },
             [&](std::size_t b) { return s.bubbles.gas_constant[b] / (e[b].area * s.box.depth); });
  cell_array("deformation", [](std::size_t) { return 0.0; },
             [&](std::size_t b) { return e[b].semi_major / e[b].semi_minor - 1; });
  cell_array("orientation", [](std::size_t) { return 0.0; }, [&](std::size_t b) { return e[b].orientation; });
  out += "</CellData>\n";
  out += "<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t w = 0; w < nw; ++w) out += fmt::format("{} {}\n", n + 2 * w, n + 2 * w + 1);
  out += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t w = 0; w < nw; ++w) out += fmt::format("{}\n", 2 * (w + 1));
  out += "</DataArray>\n</Lines>\n";
  out += "<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += fmt::format("{}\n", i);
  out += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t b = 0; b < s.bubble_count(); ++b) out += fmt::format("{}\n", s.bubbles.first[b] + s.bubbles.count[b]);
  out += "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return out;
}

class Snapshots : public Observable {
 public:
  // "every": steps between snapshots (0: none); "at_hold_ends": wall shear rates (1/s) whose
  // holds end with a snapshot (the shear driver's windows), so that a long sweep keeps a few.
  Snapshots(Params& p, const BuildContext&) {
    at_ends_ = p.reals("at_hold_ends", std::vector<double>{}, 0, Bound::positive());
    every = p.integer("every", at_ends_.empty() ? 10000 : 0, Bound::at_least(0));
    if (every == 0 && at_ends_.empty())
      p.fail("every", "0 takes no snapshot: give a number of steps, or at_hold_ends");
    files = {"snapshots.pvd", "snapshots"};
  }
  void end_window(const Simulation& sim, double label) override {
    for (double r : at_ends_)
      if (std::abs(label - r) <= 1e-3 * r) {
        if (entries_.empty() || entries_.back().step != sim.state.step) sample(sim);
        return;
      }
  }
  void start(const Simulation& sim, const std::string& dir, const std::string&) override {
    dir_ = dir;
    if (dir.empty()) return;
    std::filesystem::create_directories(dir + "/snapshots");
    // On a resumed run, keep the index entries up to the resumed step.
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const auto& e) { return e.step > sim.state.step; }),
                   entries_.end());
  }
  void sample(const Simulation& sim) override {
    if (dir_.empty()) return;
    const std::string name = fmt::format("snapshots/snap_{:010d}.vtp", sim.state.step);
    write_file_atomic(dir_ + "/" + name, vtp_text(sim.state));
    entries_.push_back({sim.state.step, sim.state.time, name});
    std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& e : entries_)
      pvd += fmt::format("<DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", e.time, e.file);
    pvd += "</Collection>\n</VTKFile>\n";
    write_file_atomic(dir_ + "/snapshots.pvd", pvd);
  }
  json save() const override {
    json j = json::array();
    for (const auto& e : entries_)
      j.push_back({{"step", e.step}, {"time", e.time}, {"file", e.file}});
    return {{"entries", j}};
  }
  void restore(const json& j) override {
    entries_.clear();
    for (const auto& e : j.at("entries"))
      entries_.push_back({e.at("step").get<long long>(), e.at("time").get<double>(),
                          e.at("file").get<std::string>()});
  }
  // Format 1: a list of [step, time, file].
  void restore_format1(const json& j) override {
    entries_.clear();
    for (const auto& e : j) entries_.push_back({e[0].get<long long>(), e[1].get<double>(), e[2].get<std::string>()});
  }

 private:
  struct Entry {
    long long step;
    double time;
    std::string file;
  };
  std::string dir_;
  std::vector<Entry> entries_;
  std::vector<double> at_ends_;
};

DYSMAL_REGISTER_OBSERVABLE("snapshots", Snapshots, "VTK .vtp snapshots of bubbles and walls with a .pvd index")

}  // namespace dysmal
