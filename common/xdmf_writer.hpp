#pragma once
/// \file xdmf_writer.hpp
/// The XDMF 3 sidecars that let ParaView (and other XDMF readers) open a run file.
///
/// RUN.xmf is the fluid grid, a 2DRectMesh of the cells, as a temporal collection of the
/// snapshots; every cell dataset of a snapshot is an attribute of it: ny x nx datasets as
/// scalars (p_cell as "p", solid_phi_s, the SLS maps, each fluid's level set), ny x nx x 3
/// as vectors (velocity_cell as "velocity"). Each mesh a back-end writes (ZFM's bodies)
/// gets a file of its own, RUN_MESH.xmf, a temporal collection of triangle grids with
/// their scalar node fields (stress_xx, reference_X, ...). In one file, the fluid grid and a mesh
/// had to share a spatial collection, and ParaView's default reader for it
/// (Xdmf3ReaderS) folded the two into one block and drew a grey square.
#include <string>
#include <vector>

#include "grid.hpp"
#include "hdf5_file.hpp"
#include "solid_model.hpp"

namespace fsiv {

struct XdmfSnapshot {
  struct Dataset {
    std::string name;
    std::vector<hsize_t> dims;
  };
  std::string group;  ///< the name under /snapshots
  double t = 0;
  std::vector<Dataset> datasets;
  std::vector<SnapshotMesh> meshes;
};

/// The datasets of one snapshot group, for its XdmfSnapshot.
std::vector<XdmfSnapshot::Dataset> snapshot_datasets(const Hdf5Group& snapshot);

/// Writes RUN.xmf beside `h5_path` (RUN.h5) and RUN_MESH.xmf for each mesh, each to a
/// temporary name first.
void write_xdmf(const std::string& h5_path, const Grid& grid, const std::vector<XdmfSnapshot>& snapshots);

}  // namespace fsiv
