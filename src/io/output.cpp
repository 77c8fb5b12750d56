#include "crownsph/io/output.hpp"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "crownsph/error.hpp"

namespace crownsph {

namespace {
std::string frame_name(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", k);
  return buf;
}
}  // namespace

OutputWriter::OutputWriter(const std::string& dir) : dir_(dir) {
  file_ = h5::create_file(dir + "/particles.h5");
  h5::attr(file_.get(), "format", std::string("crownsph particles 1"));
  h5::create_group(file_.get(), "frames");
  csv_.open(dir + "/diagnostics.csv");
  if (!csv_) throw SystemError("cannot write " + dir + "/diagnostics.csv");
  csv_ << "t [s],step,dt [s],n_fluid,mass [kg/m],kinetic_energy [J/m],potential_energy [J/m],"
          "max_density_deviation [-],fluid_past_walls,wall_time [s]\n";
  csv_.flush();
}

void OutputWriter::write_frame(const Frame& f) {
  h5::Handle frames = h5::open_group(file_.get(), "frames");
  h5::Handle g = h5::create_group(frames.get(), frame_name(times_.size()));
  h5::attr(g.get(), "time", f.time);
  h5::attr(g.get(), "dt", f.dt);
  h5::attr(g.get(), "step", f.step);
  h5::write(g.get(), "id", f.id);
  h5::write(g.get(), "kind", f.kind);
  h5::write(g.get(), "x", f.x, "m");
  h5::write(g.get(), "y", f.y, "m");
  h5::write(g.get(), "u", f.u, "m/s");
  h5::write(g.get(), "v", f.v, "m/s");
  h5::write(g.get(), "rho", f.rho, "kg/m^3");
  h5::write(g.get(), "p", f.p, "Pa");
  h5::attr(g.get(), "complete", std::int64_t{1});  // written last: a torn frame lacks it
  g.reset();
  frames.reset();
  h5::flush(file_.get());
  times_.push_back(f.time);
  sizes_.push_back(f.size());
  write_xdmf();
}

void OutputWriter::attribute(const std::string& name, double value) {
  h5::attr(file_.get(), name, value);
}

void OutputWriter::write_diagnostics(const DiagnosticsRow& r) {
  csv_ << std::setprecision(10) << r.t << ',' << r.step << ',' << r.dt << ',' << r.n_fluid << ','
       << r.mass << ',' << r.kinetic << ',' << r.potential << ',' << r.max_density_dev << ','
       << r.past_walls << ',' << r.wall_time << '\n';
  csv_.flush();
}

void OutputWriter::write_xdmf() const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
    << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < times_.size(); ++k) {
    const std::string path = "particles.h5:/frames/" + frame_name(k) + "/";
    const std::size_t n = sizes_[k];
    auto item = [&](const std::string& name, const char* type, int prec) {
      x << "<DataItem Dimensions=\"" << n << "\" NumberType=\"" << type << "\" Precision=\"" << prec
        << "\" Format=\"HDF\">" << path << name << "</DataItem>\n";
    };
    x << "<Grid Name=\"frame" << k << "\" GridType=\"Uniform\">\n<Time Value=\""
      << std::setprecision(12) << times_[k]
      << "\"/>\n<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "<Geometry GeometryType=\"X_Y\">\n";
    item("x", "Float", 8);
    item("y", "Float", 8);
    x << "</Geometry>\n";
    for (const char* a : {"u", "v", "rho", "p"}) {
      x << "<Attribute Name=\"" << a << "\" AttributeType=\"Scalar\" Center=\"Node\">\n";
      item(a, "Float", 8);
      x << "</Attribute>\n";
    }
    x << "<Attribute Name=\"kind\" AttributeType=\"Scalar\" Center=\"Node\">\n";
    item("kind", "UChar", 1);
    x << "</Attribute>\n</Grid>\n";
  }
  x << "</Grid>\n</Domain>\n</Xdmf>\n";
  write_file_atomically(dir_ + "/particles.xdmf", x.str());
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw SystemError("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw SystemError("cannot rename " + tmp + ": " + ec.message());
}

std::size_t count_frames(const std::string& path) {
  h5::Handle f = h5::open_file(path, false);
  h5::Handle frames = h5::open_group(f.get(), "frames");
  return h5::children(frames.get()).size();
}

Frame read_frame(const std::string& path, std::size_t index) {
  h5::Handle f = h5::open_file(path, false);
  h5::Handle frames = h5::open_group(f.get(), "frames");
  const std::string name = frame_name(index);
  if (!h5::exists(frames.get(), name))
    throw SystemError(path + ": no frame " + std::to_string(index));
  h5::Handle g = h5::open_group(frames.get(), name);
  Frame fr;
  fr.time = h5::read_attr_double(g.get(), "time");
  fr.dt = h5::read_attr_double(g.get(), "dt");
  fr.step = h5::read_attr_int(g.get(), "step");
  fr.id = h5::read_ints(g.get(), "id");
  fr.kind = h5::read_bytes(g.get(), "kind");
  fr.x = h5::read_doubles(g.get(), "x");
  fr.y = h5::read_doubles(g.get(), "y");
  fr.u = h5::read_doubles(g.get(), "u");
  fr.v = h5::read_doubles(g.get(), "v");
  fr.rho = h5::read_doubles(g.get(), "rho");
  fr.p = h5::read_doubles(g.get(), "p");
  return fr;
}

}  // namespace crownsph
