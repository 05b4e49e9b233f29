// SPDX-License-Identifier: GPL-2.0-only
// VTK XML UnstructuredGrid writer, raw binary appended data (UInt64 headers).
#include "output/vtk_writer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "core/file_ptr.h"

namespace bga {

namespace {

  template <class T>
  VtuWriter::Array make_array(const std::string &name, const char *type, const T *v, int ncomp,
                              std::vector<std::string> cn)
  {
    VtuWriter::Array a;
    a.name = name;
    a.type = type;
    a.data = v;
    a.elem_size = sizeof(T);
    a.ncomp = ncomp;
    a.comp_names = std::move(cn);
    return a;
  }

  std::string xml_escape(const std::string &s)
  {
    std::string o;
    for (char c : s) {
      if (c == '&')
        o += "&amp;";
      else if (c == '<')
        o += "&lt;";
      else if (c == '>')
        o += "&gt;";
      else if (c == '"')
        o += "&quot;";
      else
        o += c;
    }
    return o;
  }

  std::string comment_text(const std::string &c)
  {
    std::string o = c;
    for (size_t p; (p = o.find("--")) != std::string::npos;) o.replace(p, 2, "- -");
    return o;
  }

}    // namespace

void VtuWriter::set_points(const double *xyz, size_t n)
{
  points_ = xyz;
  npoints_ = n;
}
void VtuWriter::set_cells(const int32_t *conn, size_t ncells, int nodes, VtkCellType type)
{
  conn_ = conn;
  ncells_ = ncells;
  nodes_ = nodes;
  ctype_ = type;
  vertex_cells_ = false;
}
void VtuWriter::set_cells_generated(size_t ncells, int nodes, VtkCellType type, Generator gen)
{
  conn_ = nullptr;
  ncells_ = ncells;
  nodes_ = nodes;
  ctype_ = type;
  vertex_cells_ = false;
  conn_gen_ = std::move(gen);
}

namespace {
  size_t type_size(const std::string &t)
  {
    if (t == "Float32" || t == "Int32") return 4;
    if (t == "UInt8") return 1;
    throw std::invalid_argument("VtuWriter: generated arrays are Float32, Int32 or UInt8, not " +
                                t);
  }
}    // namespace

void VtuWriter::add_point_data_generated(const std::string &n, const char *type, int c,
                                         Generator gen, std::vector<std::string> cn)
{
  Array a = make_array(n, type, static_cast<const uint8_t *>(nullptr), c, std::move(cn));
  a.elem_size = type_size(type);
  a.gen = std::move(gen);
  pdata_.push_back(std::move(a));
}

void VtuWriter::add_cell_data_generated(const std::string &n, const char *type, int c,
                                        Generator gen, std::vector<std::string> cn)
{
  Array a = make_array(n, type, static_cast<const uint8_t *>(nullptr), c, std::move(cn));
  a.elem_size = type_size(type);
  a.gen = std::move(gen);
  cdata_.push_back(std::move(a));
}

void VtuWriter::set_vertex_cells()
{
  vertex_cells_ = true;
  conn_ = nullptr;
  nodes_ = 1;
  ctype_ = VTK_VERTEX;
}

void VtuWriter::add_point_data(const std::string &n, const double *v, int c,
                               std::vector<std::string> cn)
{
  pdata_.push_back(make_array(n, "Float64", v, c, std::move(cn)));
}
void VtuWriter::add_point_data(const std::string &n, const float *v, int c,
                               std::vector<std::string> cn)
{
  pdata_.push_back(make_array(n, "Float32", v, c, std::move(cn)));
}
void VtuWriter::add_point_data(const std::string &n, const int32_t *v, int c)
{
  pdata_.push_back(make_array(n, "Int32", v, c, {}));
}
void VtuWriter::add_point_data(const std::string &n, const int64_t *v, int c)
{
  pdata_.push_back(make_array(n, "Int64", v, c, {}));
}
void VtuWriter::add_point_data(const std::string &n, const uint8_t *v, int c)
{
  pdata_.push_back(make_array(n, "UInt8", v, c, {}));
}
void VtuWriter::add_cell_data(const std::string &n, const double *v, int c,
                              std::vector<std::string> cn)
{
  cdata_.push_back(make_array(n, "Float64", v, c, std::move(cn)));
}
void VtuWriter::add_cell_data(const std::string &n, const float *v, int c,
                              std::vector<std::string> cn)
{
  cdata_.push_back(make_array(n, "Float32", v, c, std::move(cn)));
}
void VtuWriter::add_cell_data(const std::string &n, const int32_t *v, int c)
{
  cdata_.push_back(make_array(n, "Int32", v, c, {}));
}
void VtuWriter::add_cell_data(const std::string &n, const uint8_t *v, int c)
{
  cdata_.push_back(make_array(n, "UInt8", v, c, {}));
}

void VtuWriter::add_point_data_f32(const std::string &n, const double *v, int c,
                                   std::vector<std::string> cn)
{
  Array a = make_array(n, "Float32", v, c, std::move(cn));
  a.elem_size = 4;
  a.from_double = true;
  pdata_.push_back(std::move(a));
}
void VtuWriter::add_cell_data_f32(const std::string &n, const double *v, int c,
                                  std::vector<std::string> cn)
{
  Array a = make_array(n, "Float32", v, c, std::move(cn));
  a.elem_size = 4;
  a.from_double = true;
  cdata_.push_back(std::move(a));
}

void VtuWriter::write(const std::string &path) const
{
  const size_t ncells = vertex_cells_ ? npoints_ : ncells_;
  // appended blocks in order: points, [pdata], [cdata], connectivity, offsets, types
  std::string xml;
  uint64_t offset = 0;
  auto block = [&](uint64_t nbytes) {
    uint64_t o = offset;
    offset += 8 + nbytes;
    return o;
  };
  auto arr_xml = [&](const Array &a, size_t ntuples) {
    std::string s = "        <DataArray type=\"" + a.type + "\" Name=\"" + xml_escape(a.name) +
        "\" NumberOfComponents=\"" + std::to_string(a.ncomp) + "\"";
    for (size_t i = 0; i < a.comp_names.size(); ++i)
      s += " ComponentName" + std::to_string(i) + "=\"" + xml_escape(a.comp_names[i]) + "\"";
    s += " format=\"appended\" offset=\"" + std::to_string(block(ntuples * a.ncomp * a.elem_size)) +
        "\"/>\n";
    return s;
  };
  xml += "<?xml version=\"1.0\"?>\n";
  if (!comment_.empty()) xml += "<!--\n" + comment_text(comment_) + "\n-->\n";
  xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n";
  xml += "  <UnstructuredGrid>\n";
  xml += "    <Piece NumberOfPoints=\"" + std::to_string(npoints_) + "\" NumberOfCells=\"" +
      std::to_string(ncells) + "\">\n";
  xml += "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"appended\" offset=\"" +
      std::to_string(block(npoints_ * 24)) + "\"/>\n      </Points>\n";
  xml += "      <PointData>\n";
  for (const auto &a : pdata_) xml += arr_xml(a, npoints_);
  xml += "      </PointData>\n      <CellData>\n";
  for (const auto &a : cdata_) xml += arr_xml(a, ncells);
  xml += "      </CellData>\n      <Cells>\n";
  xml += "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\"" +
      std::to_string(block(ncells * nodes_ * 4)) + "\"/>\n";
  xml += "        <DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"" +
      std::to_string(block(ncells * 4)) + "\"/>\n";
  xml += "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" +
      std::to_string(block(ncells)) + "\"/>\n";
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n "
         "  _";

  FilePtr fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw InputError("cannot write " + path + ": " + std::strerror(errno));
  std::FILE *f = fp.get();
  std::setvbuf(f, nullptr, _IOFBF, 1 << 20);
  bool ok = std::fwrite(xml.data(), 1, xml.size(), f) == xml.size();
  auto put = [&](const void *d, uint64_t nbytes) {
    ok = ok && std::fwrite(&nbytes, 8, 1, f) == 1;
    if (nbytes) ok = ok && std::fwrite(d, 1, nbytes, f) == nbytes;
  };
  std::vector<float> fbuf;
  std::vector<uint8_t> gbuf;
  // generated data: chunks of `chunk` tuples through a reused buffer
  auto put_generated = [&](const Generator &gen, size_t ntuples, size_t tuple_bytes) {
    const size_t chunk = size_t(1) << 15;
    uint64_t nbytes = ntuples * tuple_bytes;
    ok = ok && std::fwrite(&nbytes, 8, 1, f) == 1;
    gbuf.resize(chunk * tuple_bytes);
    for (size_t s = 0; s < ntuples && ok; s += chunk) {
      size_t m = std::min(chunk, ntuples - s);
      gen(s, m, gbuf.data());
      ok = std::fwrite(gbuf.data(), tuple_bytes, m, f) == m;
    }
  };
  auto put_array = [&](const Array &a, size_t ntuples) {
    if (a.gen) {
      put_generated(a.gen, ntuples, a.elem_size * static_cast<size_t>(a.ncomp));
      return;
    }
    if (!a.from_double) {
      put(a.data, ntuples * a.ncomp * a.elem_size);
      return;
    }
    const size_t nval = ntuples * a.ncomp, chunk = size_t(1) << 16;
    uint64_t nbytes = nval * 4;
    ok = ok && std::fwrite(&nbytes, 8, 1, f) == 1;
    const double *d = static_cast<const double *>(a.data);
    fbuf.resize(chunk);
    for (size_t s = 0; s < nval; s += chunk) {
      size_t m = std::min(chunk, nval - s);
      for (size_t i = 0; i < m; ++i) fbuf[i] = static_cast<float>(d[s + i]);
      ok = ok && std::fwrite(fbuf.data(), 4, m, f) == m;
    }
  };
  put(points_, npoints_ * 24);
  for (const auto &a : pdata_) put_array(a, npoints_);
  for (const auto &a : cdata_) put_array(a, ncells);
  // connectivity, offsets, types generated in chunks
  const size_t chunk = 1 << 16;
  std::vector<int32_t> tmp(chunk * static_cast<size_t>(nodes_));
  uint64_t nb = ncells * nodes_ * 4;
  if (conn_gen_) {
    put_generated(conn_gen_, ncells, 4 * static_cast<size_t>(nodes_));
  } else {
    ok = ok && std::fwrite(&nb, 8, 1, f) == 1;
  }
  if (conn_gen_) {
  } else if (vertex_cells_) {
    for (size_t s = 0; s < ncells; s += chunk) {
      size_t m = std::min(chunk, ncells - s);
      for (size_t i = 0; i < m; ++i) tmp[i] = static_cast<int32_t>(s + i);
      ok = ok && std::fwrite(tmp.data(), 4, m, f) == m;
    }
  } else if (nb) {
    ok = ok && std::fwrite(conn_, 1, nb, f) == nb;
  }
  nb = ncells * 4;
  ok = ok && std::fwrite(&nb, 8, 1, f) == 1;
  for (size_t s = 0; s < ncells; s += chunk) {
    size_t m = std::min(chunk, ncells - s);
    for (size_t i = 0; i < m; ++i) tmp[i] = static_cast<int32_t>((s + i + 1) * nodes_);
    ok = ok && std::fwrite(tmp.data(), 4, m, f) == m;
  }
  nb = ncells;
  ok = ok && std::fwrite(&nb, 8, 1, f) == 1;
  std::vector<uint8_t> types(std::min(chunk, ncells), static_cast<uint8_t>(ctype_));
  for (size_t s = 0; s < ncells; s += chunk) {
    size_t m = std::min(chunk, ncells - s);
    ok = ok && std::fwrite(types.data(), 1, m, f) == m;
  }
  const char *tail = "\n  </AppendedData>\n</VTKFile>\n";
  ok = ok && std::fputs(tail, f) >= 0;
  ok = (std::fclose(fp.release()) == 0) && ok;
  if (!ok) throw InputError("error writing " + path + ": " + std::strerror(errno));
}

void write_pvd(const std::string &path, const std::vector<std::pair<double, std::string>> &entries,
               const std::string &comment)
{
  FilePtr fp(std::fopen(path.c_str(), "w"));
  if (!fp) throw InputError("cannot write " + path + ": " + std::strerror(errno));
  std::FILE *f = fp.get();
  std::fprintf(f, "<?xml version=\"1.0\"?>\n");
  if (!comment.empty()) std::fprintf(f, "<!--\n%s\n-->\n", comment_text(comment).c_str());
  std::fprintf(f,
               "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  "
               "<Collection>\n");
  for (const auto &e : entries)
    std::fprintf(f, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"%s\"/>\n",
                 e.first, xml_escape(e.second).c_str());
  std::fprintf(f, "  </Collection>\n</VTKFile>\n");
  if (std::fclose(fp.release()) != 0) throw InputError("error writing " + path);
}

}    // namespace bga
