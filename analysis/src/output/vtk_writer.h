// SPDX-License-Identifier: GPL-2.0-only
// VTK XML UnstructuredGrid (.vtu, raw binary appended data) and ParaView .pvd writers.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace bga {

// VTK cell type ids
enum VtkCellType : uint8_t { VTK_VERTEX = 1, VTK_LINE = 3, VTK_TRIANGLE = 5, VTK_TETRA = 10 };

// Arrays are NOT copied: every pointer given must stay valid until write() returns.
class VtuWriter {
 public:
  void set_points(const double *xyz, size_t npoints);    // 3 doubles per point
  // All cells with the same number of nodes and type; connectivity has nodes*ncells ints.
  void set_cells(const int32_t *connectivity, size_t ncells, int nodes_per_cell, VtkCellType type);
  // Vertex cells, one per point (for point clouds such as fracture logs).
  void set_vertex_cells();
  // Data arrays, ncomp components per tuple; names may carry component names
  // (e.g. {"XX","YY","ZZ","XY","YZ","XZ"} for a symmetric tensor).
  void add_point_data(const std::string &name, const double *v, int ncomp,
                      std::vector<std::string> comp_names = {});
  void add_point_data(const std::string &name, const float *v, int ncomp,
                      std::vector<std::string> comp_names = {});
  void add_point_data(const std::string &name, const int32_t *v, int ncomp);
  void add_point_data(const std::string &name, const int64_t *v, int ncomp);
  void add_point_data(const std::string &name, const uint8_t *v, int ncomp);
  void add_cell_data(const std::string &name, const double *v, int ncomp,
                     std::vector<std::string> comp_names = {});
  void add_cell_data(const std::string &name, const float *v, int ncomp,
                     std::vector<std::string> comp_names = {});
  void add_cell_data(const std::string &name, const int32_t *v, int ncomp);
  // Double arrays written as Float32 (converted in chunks while writing).
  void add_point_data_f32(const std::string &name, const double *v, int ncomp,
                          std::vector<std::string> comp_names = {});
  void add_cell_data_f32(const std::string &name, const double *v, int ncomp,
                         std::vector<std::string> comp_names = {});
  void add_cell_data(const std::string &name, const uint8_t *v, int ncomp);
  // Arrays computed while writing (no full copy in memory): gen(first, count, out)
  // writes tuples [first, first+count) to out (count * ncomp values of the type;
  // calls come in increasing order of first). type: "Float32", "Int32" or "UInt8".
  using Generator = std::function<void(size_t first, size_t count, void *out)>;
  void add_point_data_generated(const std::string &name, const char *type, int ncomp, Generator gen,
                                std::vector<std::string> comp_names = {});
  void add_cell_data_generated(const std::string &name, const char *type, int ncomp, Generator gen,
                               std::vector<std::string> comp_names = {});
  // Cells whose connectivity is generated (nodes_per_cell int32 per cell), see above.
  void set_cells_generated(size_t ncells, int nodes_per_cell, VtkCellType type, Generator gen);
  // Free text put in an XML comment at the top of the file.
  void set_comment(const std::string &c) { comment_ = c; }
  // Writes the file; throws InputError (naming the path) if it cannot be written.
  void write(const std::string &path) const;

  struct Array {
    std::string name, type;    // type: Float64, Float32, Int32, Int64, UInt8
    const void *data = nullptr;
    size_t elem_size = 0;
    int ncomp = 1;
    std::vector<std::string> comp_names;
    bool from_double = false;    // data are doubles, written as Float32
    Generator gen;               // set: data computed by gen while writing (data unused)
  };

 private:
  const double *points_ = nullptr;
  size_t npoints_ = 0;
  const int32_t *conn_ = nullptr;
  size_t ncells_ = 0;
  int nodes_ = 0;
  VtkCellType ctype_ = VTK_TETRA;
  bool vertex_cells_ = false;
  Generator conn_gen_;
  std::vector<Array> pdata_, cdata_;
  std::string comment_;
};

// ParaView collection: (time, file relative to the .pvd) pairs.
void write_pvd(const std::string &path, const std::vector<std::pair<double, std::string>> &entries,
               const std::string &comment = "");

}    // namespace bga
