#include "xdmf_writer.hpp"

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "write_error.hpp"

namespace fsiv {

namespace {

std::string basename(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

std::string dims_text(const std::vector<hsize_t>& dims) {
  std::string out;
  for (hsize_t d : dims) out += (out.empty() ? "" : " ") + std::to_string(d);
  return out;
}

/// A dataset of the run file.
std::string item(const std::string& h5, const std::string& dims, const std::string& path, const char* type = "Float") {
  return std::string("<DataItem Dimensions=\"") + dims + "\" NumberType=\"" + type + "\"" +
         (std::string(type) == "Float" ? " Precision=\"8\"" : "") + " Format=\"HDF\">" + h5 + ":" + path +
         "</DataItem>";
}

const char* head = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
const char* tail = "  </Grid>\n </Domain>\n</Xdmf>\n";

std::string fluid_file(const std::string& h5, const Grid& g, const std::vector<XdmfSnapshot>& snapshots) {
  const hsize_t nx = static_cast<hsize_t>(g.nx), ny = static_cast<hsize_t>(g.ny);
  std::ostringstream out;
  out << head << "  <Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfSnapshot& snap : snapshots) {
    const std::string base = "/snapshots/" + snap.group + "/";
    out << "   <Grid Name=\"" << snap.group << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << snap.t << "\"/>\n"
        << "    <Topology TopologyType=\"2DRectMesh\" Dimensions=\"" << ny + 1 << " " << nx + 1 << "\"/>\n"
        << "    <Geometry GeometryType=\"VXVY\">\n     " << item(h5, std::to_string(nx + 1), "/grid/x_nodes")
        << "\n     " << item(h5, std::to_string(ny + 1), "/grid/y_nodes") << "\n    </Geometry>\n";
    for (const auto& d : snap.datasets) {
      const bool scalar = d.dims == std::vector<hsize_t>{ny, nx}, vector = d.dims == std::vector<hsize_t>{ny, nx, 3};
      if (!scalar && !vector) continue;  // faces, meshes, texts
      const std::string name = d.name == "p_cell" ? "p" : d.name == "velocity_cell" ? "velocity" : d.name;
      out << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << (scalar ? "Scalar" : "Vector")
          << "\" Center=\"Cell\">\n     " << item(h5, dims_text(d.dims), base + d.name) << "\n    </Attribute>\n";
    }
    out << "   </Grid>\n";
  }
  out << tail;
  return out.str();
}

std::string mesh_file(const std::string& h5, const std::string& mesh, const std::vector<XdmfSnapshot>& snapshots) {
  std::ostringstream out;
  out << head << "  <Grid Name=\"" << mesh << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const XdmfSnapshot& snap : snapshots)
    for (const SnapshotMesh& m : snap.meshes) {
      if (m.name != mesh) continue;
      const std::string base = "/snapshots/" + snap.group + "/" + m.name + "_";
      out << "   <Grid Name=\"" << snap.group << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << snap.t << "\"/>\n"
          << "    <Topology TopologyType=\"Triangle\" NumberOfElements=\"" << m.triangles << "\">\n     "
          << item(h5, std::to_string(m.triangles) + " 3", base + "triangles", "Int") << "\n    </Topology>\n"
          << "    <Geometry GeometryType=\"XY\">\n     " << item(h5, std::to_string(m.nodes) + " 2", base + "nodes")
          << "\n    </Geometry>\n";
      for (const std::string& f : m.node_fields)
        out << "    <Attribute Name=\"" << f << "\" AttributeType=\"Scalar\" Center=\"Node\">\n     "
            << item(h5, std::to_string(m.nodes), base + f) << "\n    </Attribute>\n";
      out << "   </Grid>\n";
    }
  out << tail;
  return out.str();
}

}  // namespace

std::vector<XdmfSnapshot::Dataset> snapshot_datasets(const Hdf5Group& snapshot) {
  std::vector<XdmfSnapshot::Dataset> out;
  for (const std::string& name : snapshot.children()) out.push_back({name, snapshot.dims(name)});
  return out;
}

void write_xdmf(const std::string& h5_path, const Grid& grid, const std::vector<XdmfSnapshot>& snapshots) {
  const size_t dot = h5_path.rfind(".h5");
  const std::string stem = h5_path.substr(0, dot == std::string::npos ? h5_path.size() : dot);
  const std::string h5 = basename(h5_path);
  write_file(stem + ".xmf", fluid_file(h5, grid, snapshots));
  std::set<std::string> meshes;
  for (const XdmfSnapshot& s : snapshots)
    for (const SnapshotMesh& m : s.meshes) meshes.insert(m.name);
  for (const std::string& mesh : meshes) write_file(stem + "_" + mesh + ".xmf", mesh_file(h5, mesh, snapshots));
}

}  // namespace fsiv
