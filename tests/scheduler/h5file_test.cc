#include "scheduler/h5file.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

#include "scheduler/atomic_file.h"

namespace openkrash::h5 {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "okh5-XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    REQUIRE(::mkdtemp(buf.data()) != nullptr);
    path_ = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const {
    return path_ + "/" + name;
  }
  const std::string& path() const { return path_; }
  std::set<std::string> Names() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) {
      out.insert(e.path().filename().string());
    }
    return out;
  }

 private:
  std::string path_;
};

uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof(b));
  return b;
}

// Values that a lossy path would change: signed zero, subnormals, extremes,
// non-finite values, and numbers with all mantissa bits used.
std::vector<double> AwkwardValues() {
  using L = std::numeric_limits<double>;
  return {0.0,         -0.0,         L::denorm_min(), -L::denorm_min(),
          L::min(),    -L::min(),    L::max(),        L::lowest(),
          1e-300,      -1e300,       L::infinity(),   -L::infinity(),
          L::quiet_NaN(), 0.1,       1.0 / 3.0,       -2.718281828459045,
          L::epsilon()};
}

// Raw HDF5 access to properties the wrapper does not expose.
struct DatasetLayout {
  H5D_layout_t layout;
  std::vector<hsize_t> chunk;
  std::vector<H5Z_filter_t> filters;
  unsigned deflate_level = 0;
};

DatasetLayout LayoutOf(const File& file, const std::string& path) {
  DatasetLayout out;
  hid_t ds = H5Dopen2(file.id(), path.c_str(), H5P_DEFAULT);
  REQUIRE(ds >= 0);
  hid_t dcpl = H5Dget_create_plist(ds);
  out.layout = H5Pget_layout(dcpl);
  if (out.layout == H5D_CHUNKED) {
    hsize_t chunk[8];
    int rank = H5Pget_chunk(dcpl, 8, chunk);
    out.chunk.assign(chunk, chunk + rank);
  }
  int n = H5Pget_nfilters(dcpl);
  for (int k = 0; k < n; ++k) {
    unsigned flags = 0;
    size_t nvalues = 4;
    unsigned values[4] = {0, 0, 0, 0};
    char name[64];
    unsigned config = 0;
    H5Z_filter_t f = H5Pget_filter2(dcpl, k, &flags, &nvalues, values,
                                    sizeof(name), name, &config);
    out.filters.push_back(f);
    if (f == H5Z_FILTER_DEFLATE && nvalues > 0) out.deflate_level = values[0];
  }
  H5Pclose(dcpl);
  H5Dclose(ds);
  return out;
}

hsize_t StoredRows(const File& file, const std::string& path) {
  hid_t ds = H5Dopen2(file.id(), path.c_str(), H5P_DEFAULT);
  REQUIRE(ds >= 0);
  hid_t space = H5Dget_space(ds);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(ds);
  return dims[0];
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_CASE("an appendable series read back holds exactly the rows appended, bit "
          "for bit, across several buffer flushes") {
  TempDir dir;
  const std::vector<double> awkward = AwkwardValues();
  std::vector<double> expected;
  size_t chunk_rows = 0;
  {
    File f = File::Create(dir / "run.h5");
    AppendableDataset pos = f.CreateAppendable(
        "masses/floor/position", 3, "m", "position of the floor CG in W");
    chunk_rows = pos.chunk_rows();
    REQUIRE(chunk_rows > 1);
    const size_t nrows = 3 * chunk_rows + 7;
    for (size_t r = 0; r < nrows; ++r) {
      double row[3];
      for (int c = 0; c < 3; ++c) {
        row[c] = (r * 3 + c) % 5 == 0 ? awkward[(r * 3 + c) % awkward.size()]
                                      : std::ldexp(1.0 + r * 1e-7, c * 300 - 300);
      }
      pos.Append(row, 1);
      expected.insert(expected.end(), row, row + 3);
    }
    // A block larger than one chunk in a single call, starting mid-chunk.
    std::vector<double> block;
    for (size_t k = 0; k < 3 * (2 * chunk_rows + 1); ++k) {
      block.push_back(awkward[k % awkward.size()] * (k % 7 == 0 ? -1 : 1));
    }
    pos.Append(block.data(), block.size() / 3);
    expected.insert(expected.end(), block.begin(), block.end());
    REQUIRE(pos.rows() == expected.size() / 3);
    pos.Close();
    f.Close();
  }
  File f = File::OpenReadOnly(dir / "run.h5");
  std::vector<double> got;
  std::vector<hsize_t> dims;
  f.ReadDoubles("/masses/floor/position", got, dims);
  REQUIRE(dims == std::vector<hsize_t>{expected.size() / 3, 3});
  REQUIRE(got.size() == expected.size());
  size_t mismatches = 0;
  for (size_t k = 0; k < got.size(); ++k) mismatches += Bits(got[k]) != Bits(expected[k]);
  CHECK(mismatches == 0);
  REQUIRE(Bits(expected[35]) == Bits(-0.0));
  CHECK(Bits(got[35]) == Bits(-0.0));  // The -0.0 stays negative.
  CHECK(f.ReadAttrString("masses/floor/position", "units") == "m");
  CHECK(f.ReadAttrString("masses/floor/position", "description") ==
        "position of the floor CG in W");
}

TEST_CASE("a width-1 series is a one-dimensional dataset of its values") {
  TempDir dir;
  File f = File::Create(dir / "run.h5");
  AppendableDataset t = f.CreateAppendable("time", 1, "s", "");
  for (int k = 0; k < 10000; ++k) t.Append(k * 1e-4);
  // Readers on the same File see rows still buffered.
  std::vector<double> got;
  std::vector<hsize_t> dims;
  f.ReadDoubles("time", got, dims);
  REQUIRE(dims == std::vector<hsize_t>{10000});
  CHECK(got[9999] == 9999 * 1e-4);
  CHECK(f.ReadAttrString("/time", "units") == "s");
  CHECK_FALSE(f.HasAttr("/time", "description"));
}

TEST_CASE("appendable rows reach the file one whole chunk at a time, not one "
          "write per row") {
  TempDir dir;
  File f = File::Create(dir / "run.h5");
  AppendableDataset a = f.CreateAppendable("springs/s1/force", 2, "N", "");
  const size_t chunk = a.chunk_rows();
  const double row[2] = {1.0, 2.0};
  for (size_t r = 0; r + 1 < chunk; ++r) a.Append(row, 1);
  CHECK(StoredRows(f, "/springs/s1/force") == 0);
  a.Append(row, 1);
  CHECK(StoredRows(f, "/springs/s1/force") == chunk);
  for (size_t r = 0; r < chunk - 1; ++r) a.Append(row, 1);
  CHECK(StoredRows(f, "/springs/s1/force") == chunk);
  a.Flush();
  CHECK(StoredRows(f, "/springs/s1/force") == 2 * chunk - 1);
}

TEST_CASE("appendable and whole-array datasets are chunked at 16-64 KiB with "
          "shuffle then deflate level 1") {
  TempDir dir;
  File f = File::Create(dir / "run.h5");
  for (size_t width : {1, 3, 9, 100}) {
    const std::string path = "w" + std::to_string(width);
    AppendableDataset a = f.CreateAppendable(path, width, "", "");
    std::vector<double> row(width, 1.5);
    a.Append(row.data(), 1);
    a.Close();
    DatasetLayout l = LayoutOf(f, path);
    REQUIRE(l.layout == H5D_CHUNKED);
    REQUIRE(l.chunk.size() == (width == 1 ? 1u : 2u));
    const hsize_t bytes = 8 * l.chunk[0] * (width == 1 ? 1 : l.chunk[1]);
    CHECK(bytes >= 16 * 1024);
    CHECK(bytes <= 64 * 1024);
    CHECK(l.filters == std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE,
                                                 H5Z_FILTER_DEFLATE});
    CHECK(l.deflate_level == 1);
  }
  std::vector<double> big(200 * 300, 0.25);
  f.WriteArray("big", big.data(), {200, 300}, "Pa", "");
  DatasetLayout l = LayoutOf(f, "/big");
  REQUIRE(l.layout == H5D_CHUNKED);
  CHECK(8 * l.chunk[0] * l.chunk[1] <= 64 * 1024);
  CHECK(l.chunk[1] == 300);
  CHECK(l.deflate_level == 1);
}

TEST_CASE("thousands of series appended one row at a time read back intact") {
  TempDir dir;
  const int nseries = 2000;
  const int nrows = 300;
  {
    File f = File::Create(dir / "run.h5");
    std::vector<AppendableDataset> series;
    for (int k = 0; k < nseries; ++k) {
      series.push_back(f.CreateAppendable("beams/b" + std::to_string(k) + "/force",
                                          k % 2 ? 3 : 1, "N", ""));
    }
    for (int r = 0; r < nrows; ++r) {
      for (int k = 0; k < nseries; ++k) {
        const double row[3] = {double(r), double(k), -double(r + k)};
        series[k].Append(row, 1);
      }
    }
    // Close() flushes every series still open.
    f.Close();
    CHECK_FALSE(series[0].is_open());
  }
  File f = File::OpenReadOnly(dir / "run.h5");
  CHECK(f.List("beams").size() == static_cast<size_t>(nseries));
  for (int k : {0, 1, 1234, nseries - 1}) {
    std::vector<double> got;
    std::vector<hsize_t> dims;
    f.ReadDoubles("beams/b" + std::to_string(k) + "/force", got, dims);
    const size_t width = k % 2 ? 3 : 1;
    REQUIRE(dims[0] == static_cast<hsize_t>(nrows));
    REQUIRE(got.size() == nrows * width);
    CHECK(got[(nrows - 1) * width] == nrows - 1);
    if (width == 3) CHECK(got[(nrows - 1) * 3 + 2] == -(nrows - 1 + k));
  }
}

// --- Chunks filtered by this layer (shuffle + deflate outside HDF5) ---------

// Reads a whole dataset with nothing but HDF5's own H5Dread: the normal
// pipeline decodes the chunks.
std::vector<double> HdfRead(const std::string& file, const std::string& path,
                            std::vector<hsize_t>& dims) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  REQUIRE(ds >= 0);
  hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  dims.assign(rank, 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::vector<double> out(H5Sget_simple_extent_npoints(space));
  herr_t status = out.empty() ? 0
                              : H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                        H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(f);
  REQUIRE(status >= 0);
  return out;
}

struct StoredChunk {
  hsize_t first_row;
  unsigned filter_mask;
  hsize_t bytes;
};

std::vector<StoredChunk> StoredChunks(hid_t file, const std::string& path) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  REQUIRE(ds >= 0);
  // HDF5 1.10 mishandles H5S_ALL here; pass the dataset's own dataspace.
  hid_t space = H5Dget_space(ds);
  hsize_t n = 0;
  REQUIRE(H5Dget_num_chunks(ds, space, &n) >= 0);
  std::vector<StoredChunk> out;
  for (hsize_t k = 0; k < n; ++k) {
    hsize_t offset[2] = {0, 0};
    unsigned mask = 0;
    haddr_t addr = 0;
    hsize_t size = 0;
    REQUIRE(H5Dget_chunk_info(ds, space, k, offset, &mask, &addr, &size) >= 0);
    out.push_back({offset[0], mask, size});
  }
  H5Sclose(space);
  H5Dclose(ds);
  std::sort(out.begin(), out.end(), [](const StoredChunk& a, const StoredChunk& b) {
    return a.first_row < b.first_row;
  });
  return out;
}

// Bytes of one unfiltered chunk of a dataset of 8-byte elements.
size_t RawChunkBytes(hid_t file, const std::string& path) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  REQUIRE(ds >= 0);
  hid_t dcpl = H5Dget_create_plist(ds);
  hsize_t dims[H5S_MAX_RANK];
  const int rank = H5Pget_chunk(dcpl, H5S_MAX_RANK, dims);
  H5Pclose(dcpl);
  H5Dclose(ds);
  REQUIRE(rank > 0);
  size_t n = 8;
  for (int k = 0; k < rank; ++k) n *= dims[k];
  return n;
}

// The stored (filtered) bytes of the chunk at `first_row`.
std::vector<unsigned char> RawChunk(hid_t file, const std::string& path,
                                    hsize_t first_row, uint32_t& mask) {
  hid_t ds = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  REQUIRE(ds >= 0);
  hsize_t offset[2] = {first_row, 0};
  hsize_t size = 0;
  REQUIRE(H5Dget_chunk_storage_size(ds, offset, &size) >= 0);
  std::vector<unsigned char> bytes(size);
  REQUIRE(H5Dread_chunk(ds, H5P_DEFAULT, offset, &mask, bytes.data()) >= 0);
  H5Dclose(ds);
  return bytes;
}

size_t BitMismatches(const std::vector<double>& a, const std::vector<double>& b) {
  size_t n = a.size() == b.size() ? 0 : 1;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) n += Bits(a[k]) != Bits(b[k]);
  return n;
}

TEST_CASE("series chunks filtered outside HDF5 read back exactly through "
          "HDF5's own pipeline: many chunks, a partial last chunk, a flush "
          "mid-chunk") {
  TempDir dir;
  const std::vector<double> awkward = AwkwardValues();
  struct Case {
    std::string path;
    size_t width;
    std::vector<double> expected;
    size_t chunk_rows = 0;
  };
  std::vector<Case> cases;
  {
    File f = File::Create(dir / "run.h5");
    for (size_t width : {1, 3, 7}) {
      Case c{"s/w" + std::to_string(width), width, {}};
      AppendableDataset a = f.CreateAppendable(c.path, width, "m", "");
      c.chunk_rows = a.chunk_rows();
      auto value = [&](size_t k) {
        return k % 11 == 0 ? awkward[k % awkward.size()] : 0.5 * k - 1e-3 * (k % 17);
      };
      size_t k = 0;
      auto rows = [&](size_t n) {
        std::vector<double> block;
        for (size_t r = 0; r < n * width; ++r) block.push_back(value(k++));
        c.expected.insert(c.expected.end(), block.begin(), block.end());
        return block;
      };
      // One row at a time into chunk 0, then a flush mid-chunk.
      for (size_t r = 0; r < c.chunk_rows / 2; ++r) a.Append(rows(1).data(), 1);
      a.Flush();
      CHECK(StoredRows(f, "/" + c.path) == c.chunk_rows / 2);
      // A block completing chunk 0, filling chunks 1 and 2 and starting 3.
      const size_t n = c.chunk_rows - c.chunk_rows / 2 + 2 * c.chunk_rows + 5;
      a.Append(rows(n).data(), n);
      a.Flush();
      a.Flush();  // Nothing new: no second write.
      a.Append(rows(6).data(), 6);
      REQUIRE(a.rows() == 3 * c.chunk_rows + 11);
      a.Close();
      cases.push_back(std::move(c));
    }
    // Fewer rows than one chunk, and exactly two chunks.
    {
      Case c{"s/short", 2, {}};
      AppendableDataset a = f.CreateAppendable(c.path, 2, "", "");
      c.chunk_rows = a.chunk_rows();
      for (int r = 0; r < 5; ++r) {
        const double row[2] = {r * 0.25, -r * 1e300};
        a.Append(row, 1);
        c.expected.insert(c.expected.end(), row, row + 2);
      }
      cases.push_back(std::move(c));
    }
    {
      Case c{"s/exact", 1, {}};
      AppendableDataset a = f.CreateAppendable(c.path, 1, "", "");
      c.chunk_rows = a.chunk_rows();
      for (size_t r = 0; r < 2 * c.chunk_rows; ++r) c.expected.push_back(std::sqrt(double(r)));
      a.Append(c.expected.data(), c.expected.size());
      cases.push_back(std::move(c));
    }
    f.Close();  // Closes (and flushes) s/short and s/exact.
  }
  hid_t file = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  for (const Case& c : cases) {
    INFO(c.path);
    std::vector<hsize_t> dims;
    std::vector<double> got = HdfRead(dir / "run.h5", "/" + c.path, dims);
    const size_t nrows = c.expected.size() / c.width;
    CHECK(dims[0] == nrows);
    if (c.width > 1) CHECK(dims == std::vector<hsize_t>{nrows, c.width});
    CHECK(BitMismatches(got, c.expected) == 0);
    // One stored chunk per chunk of rows, each full-size, deflated.
    std::vector<StoredChunk> chunks = StoredChunks(file, "/" + c.path);
    REQUIRE(chunks.size() == (nrows + c.chunk_rows - 1) / c.chunk_rows);
    for (size_t k = 0; k < chunks.size(); ++k) {
      CHECK(chunks[k].first_row == k * c.chunk_rows);
      CHECK(chunks[k].filter_mask == 0);
      CHECK(chunks[k].bytes < 8 * c.chunk_rows * c.width);
    }
  }
  // A hyperslab across a chunk boundary, read by HDF5.
  {
    const Case& c = cases[1];  // width 3
    hid_t ds = H5Dopen2(file, ("/" + c.path).c_str(), H5P_DEFAULT);
    hid_t space = H5Dget_space(ds);
    hsize_t start[2] = {c.chunk_rows - 2, 1}, count[2] = {4, 2};
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    hid_t mem = H5Screate_simple(2, count, nullptr);
    double got[8];
    REQUIRE(H5Dread(ds, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, got) >= 0);
    for (size_t r = 0; r < 4; ++r) {
      for (size_t col = 0; col < 2; ++col) {
        CHECK(Bits(got[r * 2 + col]) ==
              Bits(c.expected[(start[0] + r) * 3 + 1 + col]));
      }
    }
    H5Sclose(mem);
    H5Sclose(space);
    H5Dclose(ds);
  }
  H5Fclose(file);
}

TEST_CASE("a chunk deflate cannot shrink is still stored deflated, as HDF5 "
          "1.10 does, and reads back bit for bit") {
  TempDir dir;
  std::vector<double> expected;
  size_t chunk_rows = 0;
  {
    File f = File::Create(dir / "run.h5");
    AppendableDataset a = f.CreateAppendable("noise", 1, "", "");
    chunk_rows = a.chunk_rows();
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (size_t k = 0; k < chunk_rows + 3; ++k) {
      x ^= x << 13;  // xorshift64: incompressible bit patterns, NaNs included.
      x ^= x >> 7;
      x ^= x << 17;
      double d;
      std::memcpy(&d, &x, 8);
      expected.push_back(d);
    }
    a.Append(expected.data(), expected.size());
    f.Close();
  }
  std::vector<hsize_t> dims;
  CHECK(BitMismatches(HdfRead(dir / "run.h5", "/noise", dims), expected) == 0);
  CHECK(dims == std::vector<hsize_t>{chunk_rows + 3});
  hid_t file = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::vector<StoredChunk> chunks = StoredChunks(file, "/noise");
  H5Fclose(file);
  REQUIRE(chunks.size() == 2);
  CHECK(chunks[0].filter_mask == 0u);
  CHECK(chunks[0].bytes > 8 * chunk_rows);  // Stored blocks: a few bytes more.
  CHECK(chunks[1].filter_mask == 0u);  // 3 values and zeros: deflated.
  CHECK(chunks[1].bytes < 8 * chunk_rows);
}

// Our deflate (libdeflate) and HDF5's (zlib) write different but equally
// valid streams, so the check is on what a reader gets: zlib itself
// decodes both to the same shuffled bytes, and the stream sizes stay close.
std::vector<unsigned char> ZlibInflate(const std::vector<unsigned char>& in, size_t raw_bytes) {
  std::vector<unsigned char> out(raw_bytes);
  uLongf n = static_cast<uLongf>(raw_bytes);
  REQUIRE(uncompress(out.data(), &n, in.data(), static_cast<uLong>(in.size())) == Z_OK);
  REQUIRE(n == raw_bytes);
  return out;
}

TEST_CASE("filtered chunks decode with zlib to the bytes HDF5's own shuffle "
          "and deflate produce") {
  TempDir dir;
  const std::string name = dir / "run.h5";
  const size_t width = 3;
  std::vector<double> data;
  size_t chunk_rows = 0;
  {
    File f = File::Create(name);
    AppendableDataset a = f.CreateAppendable("ours", width, "", "");
    chunk_rows = a.chunk_rows();
    for (size_t k = 0; k < (chunk_rows + 100) * width; ++k) {
      data.push_back(std::sin(k * 1e-3) * (k % 5 == 0 ? 1e6 : 1.0));
    }
    a.Append(data.data(), data.size() / width);
    a.Close();
    std::vector<double> grid(1000 * 9);
    for (size_t k = 0; k < grid.size(); ++k) grid[k] = std::cos(k * 0.01);
    f.WriteArray("ours2d", grid.data(), {1000, 9}, "", "");
    // Incompressible bit patterns: deflate emits stored blocks.
    std::vector<double> noise(2 * chunk_rows * width);
    uint64_t x = 88172645463325252ull;
    for (double& v : noise) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      std::memcpy(&v, &x, 8);
    }
    AppendableDataset n = f.CreateAppendable("oursnoise", 1, "", "");
    n.Append(noise.data(), noise.size());
    n.Close();
    // The same data written by HDF5 through its filter pipeline, with the
    // same creation properties.
    for (const auto& [src, dst, rows, cols, values] :
         {std::tuple{"/ours", "/theirs", chunk_rows + 100, width, &data},
          std::tuple{"/ours2d", "/theirs2d", size_t{1000}, size_t{9}, &grid},
          std::tuple{"/oursnoise", "/theirsnoise", noise.size(), size_t{1}, &noise}}) {
      hid_t ours = H5Dopen2(f.id(), src, H5P_DEFAULT);
      hid_t dcpl = H5Dget_create_plist(ours);
      hid_t space = H5Dget_space(ours);
      const hsize_t dims[2] = {rows, cols};
      REQUIRE(H5Sset_extent_simple(space, cols == 1 ? 1 : 2, dims, nullptr) >= 0);
      hid_t theirs = H5Dcreate2(f.id(), dst, H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                dcpl, H5P_DEFAULT);
      REQUIRE(theirs >= 0);
      REQUIRE(H5Dwrite(theirs, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       values->data()) >= 0);
      H5Dclose(theirs);
      H5Sclose(space);
      H5Pclose(dcpl);
      H5Dclose(ours);
    }
    f.Close();
  }
  hid_t file = H5Fopen(name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  for (const auto& [ours, theirs] : {std::pair{"/ours", "/theirs"},
                                     std::pair{"/ours2d", "/theirs2d"},
                                     std::pair{"/oursnoise", "/theirsnoise"}}) {
    INFO(ours);
    std::vector<StoredChunk> a = StoredChunks(file, ours);
    std::vector<StoredChunk> b = StoredChunks(file, theirs);
    REQUIRE(a.size() == b.size());
    REQUIRE(a.size() >= 2);
    for (size_t k = 0; k < a.size(); ++k) {
      uint32_t mask_a = 9, mask_b = 9;
      std::vector<unsigned char> bytes_a = RawChunk(file, ours, a[k].first_row, mask_a);
      std::vector<unsigned char> bytes_b = RawChunk(file, theirs, b[k].first_row, mask_b);
      CHECK(a[k].first_row == b[k].first_row);
      CHECK(mask_a == mask_b);
      const size_t raw = RawChunkBytes(file, ours);
      CHECK(ZlibInflate(bytes_a, raw) == ZlibInflate(bytes_b, raw));
      // Same level, same data: within 15 % of zlib's size.
      CHECK(std::abs(double(bytes_a.size()) - double(bytes_b.size())) <= 0.15 * bytes_b.size());
    }
  }
  H5Fclose(file);
}

TEST_CASE("random-looking low byte planes are stored and the rest deflated, "
          "in one zlib stream HDF5 reads back bit for bit") {
  // Values 1 + u / 2^20 with u uniform in [0, 1): sign, exponent and the
  // top 20 mantissa bits fixed (planes 4-7 constant), the low
  // 32 bits noise (planes 0-3 random).
  TempDir dir;
  const std::string name = dir / "run.h5";
  std::vector<double> mixed, noise, zeros;
  size_t chunk_rows = 0;
  {
    File f = File::Create(name);
    AppendableDataset a = f.CreateAppendable("mixed", 1, "", "");
    AppendableDataset n = f.CreateAppendable("noise", 1, "", "");
    AppendableDataset z = f.CreateAppendable("zeros", 1, "", "");
    chunk_rows = a.chunk_rows();
    uint64_t x = 0x2545F4914F6CDD1Dull;
    for (size_t k = 0; k < chunk_rows; ++k) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      mixed.push_back(1.0 + static_cast<double>(x >> 11) * 0x1p-53 * 0x1p-20);
      double d;
      std::memcpy(&d, &x, 8);
      noise.push_back(d);
      zeros.push_back(0.0);
    }
    a.Append(mixed.data(), mixed.size());
    n.Append(noise.data(), noise.size());
    z.Append(zeros.data(), zeros.size());
    f.Close();
  }
  std::vector<hsize_t> dims;
  CHECK(BitMismatches(HdfRead(name, "/mixed", dims), mixed) == 0);
  CHECK(BitMismatches(HdfRead(name, "/noise", dims), noise) == 0);
  CHECK(BitMismatches(HdfRead(name, "/zeros", dims), zeros) == 0);
  hid_t file = H5Fopen(name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const size_t raw = 8 * chunk_rows;
  auto stored_len = [](const std::vector<unsigned char>& b) {
    return static_cast<size_t>(b[3]) | static_cast<size_t>(b[4]) << 8;
  };
  uint32_t mask = 9;
  {
    // Planes 0-3 random: one stored block of 4 planes, not final, then
    // deflated planes much smaller than the 4 raw ones.
    std::vector<unsigned char> b = RawChunk(file, "/mixed", 0, mask);
    CHECK(mask == 0u);
    REQUIRE(b.size() > 7);
    CHECK(b[0] == 0x78);
    CHECK(b[2] == 0x00);  // BFINAL 0, BTYPE 00
    CHECK(stored_len(b) == 4 * chunk_rows);
    CHECK((stored_len(b) ^ (size_t{b[5]} | size_t{b[6]} << 8)) == 0xFFFF);
    CHECK(b.size() < 2 + 5 + 4 * chunk_rows + chunk_rows + 4);
    // zlib's inflate, as HDF5's filter uses it, gives the shuffled bytes.
    std::vector<unsigned char> shuffled = ZlibInflate(b, raw);
    for (size_t j = 0; j < chunk_rows; ++j) {
      unsigned char e[8];
      std::memcpy(e, &mixed[j], 8);
      for (size_t i = 0; i < 8; ++i) REQUIRE(shuffled[i * chunk_rows + j] == e[i]);
    }
  }
  {
    // All planes random: a single final stored block, 11 bytes of framing.
    std::vector<unsigned char> b = RawChunk(file, "/noise", 0, mask);
    CHECK(b[2] == 0x01);
    CHECK(stored_len(b) == raw);
    CHECK(b.size() == raw + 11);
    CHECK(ZlibInflate(b, raw).size() == raw);
  }
  {
    // Nothing random: no stored block, deflated to almost nothing.
    std::vector<unsigned char> b = RawChunk(file, "/zeros", 0, mask);
    CHECK((b[2] & 0x06) != 0x00);  // BTYPE of the first block is not stored
    CHECK(b.size() < 100);
    CHECK(ZlibInflate(b, raw) == std::vector<unsigned char>(raw, 0));
  }
  H5Fclose(file);
}

TEST_CASE("whole numeric arrays of several chunks with a partial last chunk "
          "read back exactly") {
  TempDir dir;
  // 5001 rows: chunks are spread evenly over the rows, so 5000 would
  // divide into four whole chunks.
  std::vector<double> d(5001 * 3);
  for (size_t k = 0; k < d.size(); ++k) d[k] = k % 13 == 0 ? -0.0 : 1.0 / (k + 1);
  std::vector<int64_t> i(10001);
  for (size_t k = 0; k < i.size(); ++k) {
    i[k] = static_cast<int64_t>(k * 2654435761u) - (int64_t{1} << 40);
  }
  {
    File f = File::Create(dir / "run.h5");
    f.WriteArray("d", d.data(), {5001, 3}, "m", "");
    f.WriteArray("i", i.data(), {10001}, "", "");
    f.Close();
  }
  std::vector<hsize_t> dims;
  CHECK(BitMismatches(HdfRead(dir / "run.h5", "/d", dims), d) == 0);
  CHECK(dims == std::vector<hsize_t>{5001, 3});
  File f = File::OpenReadOnly(dir / "run.h5");
  std::vector<int64_t> got;
  f.ReadInt64s("/i", got, dims);
  CHECK(dims == std::vector<hsize_t>{10001});
  CHECK(got == i);
  DatasetLayout l = LayoutOf(f, "/d");
  REQUIRE(l.layout == H5D_CHUNKED);
  CHECK(5001 % l.chunk[0] != 0);  // The last chunk is partial.
  CHECK(StoredChunks(f.id(), "/d").size() == (5001 + l.chunk[0] - 1) / l.chunk[0]);
  CHECK(StoredChunks(f.id(), "/i").size() == 3);
}

TEST_CASE("whole arrays of doubles, int64 and strings read back with their "
          "shape and units") {
  TempDir dir;
  {
    File f = File::Create(dir / "run.h5");
    std::vector<double> d(2 * 3 * 4);
    for (size_t k = 0; k < d.size(); ++k) d[k] = k * -0.5;
    f.WriteArray("a/d", d.data(), {2, 3, 4}, "m/s", "a 3-D block");
    std::vector<int64_t> i = {std::numeric_limits<int64_t>::min(), -1, 0,
                              std::numeric_limits<int64_t>::max()};
    f.WriteArray("a/i", i.data(), {4}, "", "ids");
    f.WriteArray("a/s", std::vector<std::string>{"floor", "", "Sitz Ü 1"},
                 "names");
    const double g = 9.80665;
    f.WriteArray("a/scalar", &g, {}, "m/s^2", "");
    f.WriteArray("a/empty", std::vector<double>{}, "s", "");
    f.Close();
  }
  File f = File::OpenReadOnly(dir / "run.h5");
  std::vector<double> d;
  std::vector<hsize_t> dims;
  f.ReadDoubles("/a/d", d, dims);
  CHECK(dims == std::vector<hsize_t>{2, 3, 4});
  CHECK(d[23] == 23 * -0.5);
  CHECK(f.ReadAttrString("/a/d", "units") == "m/s");
  std::vector<int64_t> i;
  f.ReadInt64s("/a/i", i, dims);
  CHECK(i == std::vector<int64_t>{std::numeric_limits<int64_t>::min(), -1, 0,
                                  std::numeric_limits<int64_t>::max()});
  CHECK(f.ReadStrings("/a/s") == std::vector<std::string>{"floor", "", "Sitz Ü 1"});
  f.ReadDoubles("/a/scalar", d, dims);
  CHECK(dims.empty());
  CHECK(d == std::vector<double>{9.80665});
  f.ReadDoubles("/a/empty", d, dims);
  CHECK(dims == std::vector<hsize_t>{0});
  CHECK(d.empty());
  CHECK(f.Dims("/a/d") == std::vector<hsize_t>{2, 3, 4});
}

TEST_CASE("string lists longer than one conversion buffer and long text "
          "read back whole") {
  // Strings are converted through a 64 KiB buffer (4096 pointers at a
  // time): 10001 strings take three passes and a partial one.
  TempDir dir;
  std::vector<std::string> values;
  for (int k = 0; k < 10001; ++k) values.push_back("case-" + std::to_string(k * 7919));
  std::string text(3 << 20, 'x');  // 3 MiB, longer than the buffer
  for (size_t k = 0; k < text.size(); k += 997) text[k] = static_cast<char>('a' + k % 26);
  {
    File f = File::Create(dir / "run.h5");
    f.WriteArray("/ids", values, "");
    f.WriteString("/provenance/model_json", text, "");
    f.Close();
  }
  File f = File::OpenReadOnly(dir / "run.h5");
  CHECK(f.ReadStrings("/ids") == values);
  CHECK(f.ReadString("/provenance/model_json") == text);
}

TEST_CASE("attributes of every type round trip on the root, groups and "
          "datasets, and a second write replaces the first") {
  TempDir dir;
  {
    File f = File::Create(dir / "run.h5");
    f.RequireGroup("beams/rail_L");
    const double one = 1.0;
    f.WriteArray("beams/rail_L/force", &one, {1}, "N", "");
    f.SetAttr("/", "openkrash_version", "0.1.0");
    f.SetAttr("/", "dt", 1e-6);
    f.SetAttr("/", "steps", int64_t{1} << 40);
    f.SetAttr("/", "threads", 4);  // A plain int goes to int64.
    f.SetAttr("beams/rail_L", "ruptured_at", std::nan(""));
    f.SetAttr("beams/rail_L", "ruptured_at", 0.0125);
    f.SetAttr("beams/rail_L/force", "peak", std::vector<double>{-0.0, 3.5, 1e308});
    f.SetAttr("beams/rail_L/force", "ids", std::vector<int64_t>{7, -8});
    f.SetAttr("beams/rail_L/force", "labels", std::vector<std::string>{"x", "y", ""});
    f.SetAttr("beams/rail_L/force", "none", std::vector<double>{});
    f.Close();
  }
  File f = File::OpenReadOnly(dir / "run.h5");
  CHECK(f.ReadAttrString("/", "openkrash_version") == "0.1.0");
  CHECK(f.ReadAttrDouble("/", "dt") == 1e-6);
  CHECK(f.ReadAttrInt("/", "steps") == int64_t{1} << 40);
  CHECK(f.ReadAttrInt("/", "threads") == 4);
  CHECK(f.ReadAttrDouble("/", "threads") == 4.0);  // Integers convert.
  CHECK(f.ReadAttrDouble("beams/rail_L", "ruptured_at") == 0.0125);
  std::vector<double> peak = f.ReadAttrDoubles("beams/rail_L/force", "peak");
  REQUIRE(peak.size() == 3);
  CHECK(Bits(peak[0]) == Bits(-0.0));
  CHECK(peak[2] == 1e308);
  CHECK(f.ReadAttrInts("beams/rail_L/force", "ids") == std::vector<int64_t>{7, -8});
  CHECK(f.ReadAttrStrings("beams/rail_L/force", "labels") ==
        std::vector<std::string>{"x", "y", ""});
  CHECK(f.ReadAttrDoubles("beams/rail_L/force", "none").empty());
  CHECK(f.HasAttr("/", "dt"));
  CHECK_FALSE(f.HasAttr("/", "nope"));
  CHECK(f.ListAttrs("/") ==
        std::vector<std::string>{"dt", "openkrash_version", "steps", "threads"});
  // Wrong kinds are errors that name the attribute.
  CHECK_THAT(ErrorOf([&] { f.ReadAttrDouble("/", "openkrash_version"); }),
             Catch::Contains("openkrash_version") && Catch::Contains("not numeric"));
  CHECK_THAT(ErrorOf([&] { f.ReadAttrString("/", "dt"); }),
             Catch::Contains("not a string"));
  CHECK_THAT(ErrorOf([&] { f.ReadAttrDouble("beams/rail_L/force", "peak"); }),
             Catch::Contains("expected one"));
}

Table SampleTable() {
  Table t;
  t.rows = 3;
  Column id{"case_id", Column::kString, {}, {}, {"c000", "c001-ä", ""}, ""};
  Column v{"impact_speed", Column::kFloat64, {5.0, -0.0, 9.25}, {}, {}, "m/s"};
  Column n{"steps", Column::kInt64, {}, {100, -1, int64_t{1} << 50}, {}, ""};
  Column status{"status", Column::kString, {}, {}, {"ok", "numerical_failure", "ok"}, ""};
  Column dri{"dri", Column::kFloat64, {12.5, 0.0, 1e-320}, {}, {}, "1"};
  t.columns = {id, v, n, status, dri};
  return t;
}

TEST_CASE("a compound table round trips its columns, strings and units") {
  TempDir dir;
  const Table t = SampleTable();
  {
    File f = File::Create(dir / "results.h5");
    f.WriteTable("cases", t, "one row per case");
    Table empty = t;
    empty.rows = 0;
    for (Column& c : empty.columns) {
      c.f.clear();
      c.i.clear();
      c.s.clear();
    }
    f.WriteTable("none", empty);
    f.Close();
  }
  File f = File::OpenReadOnly(dir / "results.h5");
  Table got = f.ReadTable("cases");
  REQUIRE(got.rows == 3);
  REQUIRE(got.columns.size() == t.columns.size());
  for (size_t c = 0; c < t.columns.size(); ++c) {
    INFO("column " << t.columns[c].name);
    CHECK(got.columns[c].name == t.columns[c].name);
    CHECK(got.columns[c].type == t.columns[c].type);
    CHECK(got.columns[c].units == t.columns[c].units);
    CHECK(got.columns[c].i == t.columns[c].i);
    CHECK(got.columns[c].s == t.columns[c].s);
    REQUIRE(got.columns[c].f.size() == t.columns[c].f.size());
    for (size_t r = 0; r < t.columns[c].f.size(); ++r) {
      CHECK(Bits(got.columns[c].f[r]) == Bits(t.columns[c].f[r]));
    }
  }
  CHECK(got.Find("status") == 3);
  CHECK(f.ReadAttrStrings("cases", "units") ==
        std::vector<std::string>{"", "m/s", "", "", "1"});
  CHECK(f.ReadAttrString("cases", "description") == "one row per case");
  Table none = f.ReadTable("none");
  CHECK(none.rows == 0);
  CHECK(none.columns.size() == 5);
}

TEST_CASE("a table whose column lengths disagree is refused, naming the column") {
  TempDir dir;
  File f = File::Create(dir / "results.h5");
  Table t = SampleTable();
  t.columns[3].s.pop_back();
  CHECK_THAT(ErrorOf([&] { f.WriteTable("cases", t); }),
             Catch::Contains("/cases") && Catch::Contains("\"status\"") &&
                 Catch::Contains("2 values"));
  CHECK_FALSE(f.Exists("cases"));
}

TEST_CASE("an external link from results.h5 resolves to the case file from "
          "any working directory") {
  TempDir dir;
  fs::create_directory(dir / "cases");
  {
    File c = File::Create(dir / "cases/c7.h5");
    const double t[3] = {0.0, 0.5, 1.0};
    c.WriteArray("time", t, {3}, "s", "");
    c.Close();
    File r = File::Create(dir / "results.h5");
    r.CreateExternalLink("cases/c7", "cases/c7.h5", "/");
    r.CreateExternalLink("cases/c8", "cases/c8.h5", "/");  // Not written yet.
    r.Close();
  }
  const fs::path cwd = fs::current_path();
  fs::current_path("/");
  File r = File::OpenReadOnly(dir / "results.h5");
  std::vector<double> t;
  std::vector<hsize_t> dims;
  r.ReadDoubles("cases/c7/time", t, dims);
  fs::current_path(cwd);
  CHECK(t == std::vector<double>{0.0, 0.5, 1.0});
  std::vector<Entry> entries = r.List("cases");
  REQUIRE(entries.size() == 2);
  CHECK(entries[0].name == "c7");
  CHECK(entries[0].kind == Kind::kExternalLink);
  CHECK_FALSE(r.Exists("cases/c8"));
  CHECK_FALSE(r.Exists("cases/c8/time"));
}

TEST_CASE("RequireGroup makes every missing level and List reports each "
          "child's kind") {
  TempDir dir;
  File f = File::Create(dir / "run.h5");
  Group g = f.RequireGroup("masses/floor");
  CHECK(g.path() == "/masses/floor");
  CHECK(f.Exists("masses"));
  CHECK(f.Exists("/masses/floor/"));
  f.RequireGroup("/masses/floor");  // Already there: opened, not an error.
  const double x = 1;
  f.WriteArray("masses/floor/mass", &x, {}, "kg", "");
  f.CreateSoftLink("floor", "masses/floor");
  f.CreateSoftLink("gone", "masses/nothing");
  std::vector<Entry> root = f.List("/");
  REQUIRE(root.size() == 3);
  CHECK(root[0].name == "floor");
  CHECK(root[0].kind == Kind::kGroup);
  CHECK(root[1].name == "gone");
  CHECK(root[1].kind == Kind::kDangling);
  CHECK(root[2].kind == Kind::kGroup);
  std::vector<Entry> floor = f.List("floor");
  REQUIRE(floor.size() == 1);
  CHECK(floor[0].kind == Kind::kDataset);
  CHECK_FALSE(f.Exists("gone"));
  CHECK_FALSE(f.Exists("masses/floor/mass/deeper"));
  CHECK_THAT(ErrorOf([&] { f.RequireGroup("masses/floor/mass"); }),
             Catch::Contains("/masses/floor/mass") &&
                 Catch::Contains("not a group"));
  CHECK_THAT(ErrorOf([&] { f.WriteArray("masses/floor/mass", &x, {}, "", ""); }),
             Catch::Contains("already exists"));
  f.Remove("masses/floor/mass");
  CHECK_FALSE(f.Exists("masses/floor/mass"));
}

TEST_CASE("the model JSON is kept verbatim as a scalar string dataset") {
  TempDir dir;
  std::string json = "{\"name\": \"sled \\u00e9\", \"beams\": [";
  while (json.size() < 300000) json += "{\"E\": 2.1e11, \"id\": \"b\"},\n";
  json += "]}";
  {
    File f = File::Create(dir / "run.h5");
    f.WriteString("provenance/model_json", json, "the model file as given");
    f.Close();
  }
  File f = File::OpenReadOnly(dir / "run.h5");
  CHECK(f.ReadString("provenance/model_json") == json);
}

TEST_CASE("opening a missing file throws an Error naming the file") {
  TempDir dir;
  const std::string path = dir / "nope.h5";
  std::string message = ErrorOf([&] { File::OpenReadOnly(path); });
  CHECK_THAT(message, Catch::Contains(path));
  CHECK_THAT(message, Catch::Contains("No such file"));
  std::ofstream(dir / "text.h5") << "not hdf5";
  CHECK_THAT(ErrorOf([&] { File::OpenReadOnly(dir / "text.h5"); }),
             Catch::Contains(dir / "text.h5") && Catch::Contains("cannot open"));
  CHECK_THAT(ErrorOf([&] { File::Create(dir / "no/such/dir/x.h5"); }),
             Catch::Contains("no/such/dir/x.h5"));
}

TEST_CASE("a missing object is an Error naming the file and the path, and "
          "HDF5 prints nothing to stderr") {
  TempDir dir;
  const std::string path = dir / "run.h5";
  File f = File::Create(path);
  f.RequireGroup("masses");
  // Capture fd 2 while failing calls run.
  const std::string err_path = dir / "stderr.txt";
  fflush(stderr);
  int saved = ::dup(2);
  int fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(fd, 2);
  std::string m1 = ErrorOf([&] { f.ReadDoubles("masses/floor/position"); });
  std::string m2 = ErrorOf([&] { f.SetAttr("springs/s9", "k", 1.0); });
  std::string m3 = ErrorOf([&] { f.ReadAttrDouble("masses", "absent"); });
  fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(fd);
  CHECK_THAT(m1, Catch::Contains(path + ":/masses/floor/position"));
  CHECK_THAT(m2, Catch::Contains(path + ":/springs/s9"));
  CHECK_THAT(m3, Catch::Contains("\"absent\""));
  CHECK(fs::file_size(err_path) == 0);
}

TEST_CASE("appending to a closed series or reading a closed file is an Error") {
  TempDir dir;
  File f = File::Create(dir / "run.h5");
  AppendableDataset a = f.CreateAppendable("x", 2, "", "");
  CHECK_THAT(ErrorOf([&] { a.Append(1.0); }), Catch::Contains("width 2"));
  CHECK_THAT(ErrorOf([&] { a.Append(std::vector<double>{1, 2, 3}); }),
             Catch::Contains("dataset width is 2"));
  a.Append(std::vector<double>{1, 2});
  a.Close();
  CHECK_THAT(ErrorOf([&] { a.Append(std::vector<double>{1, 2}); }),
             Catch::Contains("closed"));
  CHECK(f.Dims("x") == std::vector<hsize_t>{1, 2});
  f.Close();
  CHECK_THAT(ErrorOf([&] { f.Exists("x"); }), Catch::Contains("not open"));
}

TEST_CASE("a file reopened for writing accepts new objects beside the old") {
  TempDir dir;
  {
    File f = File::Create(dir / "results.h5");
    f.SetAttr("/", "n", 1);
    f.Close();
  }
  {
    File f = File::OpenReadWrite(dir / "results.h5");
    f.SetAttr("/", "n", 2);
    f.WriteTable("cases", SampleTable());
    f.Close();
  }
  File f = File::OpenReadOnly(dir / "results.h5");
  CHECK(f.ReadAttrInt("/", "n") == 2);
  CHECK(f.ReadTable("cases").rows == 3);
}

TEST_CASE("paths normalise to one absolute form") {
  CHECK(NormalizePath("") == "/");
  CHECK(NormalizePath("/") == "/");
  CHECK(NormalizePath("masses/floor/") == "/masses/floor");
  CHECK(NormalizePath("//masses//./floor") == "/masses/floor");
}

// --- Files built in memory ------------------------------------------------

// The same writes, in the order a run writer makes them: series of several
// shapes (one with a partial last chunk), whole arrays, strings, a table,
// attributes of every kind, some replaced, on the root, groups and datasets.
void WriteSampleContent(File& f) {
  AppendableDataset t = f.CreateAppendable("time", 1, "s", "time");
  AppendableDataset p =
      f.CreateAppendable("masses/floor/position", 3, "m", "p_WB", 300);
  AppendableDataset k = f.CreateAppendable("beams/b1/kr", 6, "1", "");
  for (int r = 0; r < 2000; ++r) {
    const double x = 1e-4 * r;
    t.Append(x);
    p.Append({std::sin(x), std::cos(x), -x});
    k.Append({x, 2 * x, 3 * x, 4 * x, 5 * x, 6 * x});
  }
  const std::vector<double> awkward = AwkwardValues();
  f.WriteArray("masses/floor/awkward", awkward, "m/s", "");
  const int64_t counts[6] = {1, -2, 3, -4, int64_t{1} << 60, 0};
  f.WriteArray("beams/b1/counts", counts, {3, 2}, "", "pairs");
  f.WriteArray("names", std::vector<std::string>{"a", "b\u00e9", ""}, "ids");
  f.WriteString("provenance/model_json", "{\"name\": \"x\"}", "the model");
  f.WriteTable("table", SampleTable(), "rows");
  f.SetAttr("/", "schema", "openkrash.run/1");
  f.SetAttr("/", "dt", 1e-5);
  f.SetAttr("/", "status", "running");
  f.SetAttr("/", "status", "finished");  // replaced
  f.SetAttr("/provenance", "warnings", std::vector<std::string>{"w1", "w2"});
  f.RequireGroup("summary");
  f.SetAttr("/summary", "n", int64_t{7});
  f.SetAttr("/summary", "peaks", std::vector<double>{1.5, -2.5});
  f.SetAttr("/summary", "steps", std::vector<int64_t>{});
  if (f.Exists("/beams/b1")) f.SetAttr("/beams/b1", "ruptured_at", std::nan(""));
  if (f.Exists("/beams/b2")) f.SetAttr("/beams/b2", "ruptured_at", 1.0);
  f.SetAttr("/beams/b1/kr", "units", "rad");  // replaced on an open series
  p.Close();
  f.SetAttr("/masses/floor/position", "frame", "W");
}

// What a reader of the file at `path` sees, as text: every object with its
// kind, shape, storage, filters and attributes (name, HDF5 type, value
// bits), and the bits of every dataset.
std::string ReaderView(const std::string& path) {
  const File f = File::OpenReadOnly(path);
  std::ostringstream out;
  auto type_text = [](hid_t type) {
    std::ostringstream t;
    t << H5Tget_class(type) << "/" << H5Tget_size(type);
    if (H5Tget_class(type) == H5T_STRING) {
      t << "/var" << H5Tis_variable_str(type) << "/cset" << H5Tget_cset(type)
        << "/pad" << H5Tget_strpad(type);
    }
    return t.str();
  };
  auto attrs = [&](const std::string& p) {
    for (const std::string& name : f.ListAttrs(p)) {
      hid_t a = H5Aopen_by_name(f.id(), p.c_str(), name.c_str(), H5P_DEFAULT,
                                H5P_DEFAULT);
      REQUIRE(a >= 0);
      hid_t type = H5Aget_type(a);
      hid_t space = H5Aget_space(a);
      out << "  @" << name << " " << type_text(type) << " n"
          << H5Sget_simple_extent_npoints(space) << " rank"
          << H5Sget_simple_extent_ndims(space) << " = ";
      if (H5Tget_class(type) == H5T_STRING) {
        for (const std::string& v : f.ReadAttrStrings(p, name)) out << "[" << v << "]";
      } else if (H5Tget_class(type) == H5T_FLOAT) {
        for (double v : f.ReadAttrDoubles(p, name)) out << Bits(v) << " ";
      } else {
        for (int64_t v : f.ReadAttrInts(p, name)) out << v << " ";
      }
      out << "\n";
      H5Sclose(space);
      H5Tclose(type);
      H5Aclose(a);
    }
  };
  std::function<void(const std::string&)> walk = [&](const std::string& g) {
    out << g << " group\n";
    attrs(g);
    for (const Entry& e : f.List(g)) {
      const std::string p = (g == "/" ? "" : g) + "/" + e.name;
      if (e.kind == Kind::kGroup) {
        walk(p);
        continue;
      }
      REQUIRE(e.kind == Kind::kDataset);
      const DatasetLayout layout = LayoutOf(f, p);
      out << p << " dataset layout" << layout.layout << " chunk";
      for (hsize_t c : layout.chunk) out << " " << c;
      out << " filters";
      for (H5Z_filter_t z : layout.filters) out << " " << z;
      out << " deflate" << layout.deflate_level << " dims";
      for (hsize_t d : f.Dims(p)) out << " " << d;
      hid_t ds = H5Dopen2(f.id(), p.c_str(), H5P_DEFAULT);
      hid_t type = H5Dget_type(ds);
      out << " type " << type_text(type) << "\n  data";
      if (H5Tget_class(type) == H5T_STRING) {
        for (const std::string& v : f.ReadStrings(p)) out << " [" << v << "]";
      } else if (H5Tget_class(type) == H5T_COMPOUND) {
        const Table t = f.ReadTable(p);
        for (const Column& c : t.columns) {
          out << " " << c.name << ":";
          for (double v : c.f) out << Bits(v) << ",";
          for (int64_t v : c.i) out << v << ",";
          for (const std::string& v : c.s) out << v << ",";
        }
      } else {
        for (double v : f.ReadDoubles(p)) out << " " << Bits(v);
      }
      out << "\n";
      H5Tclose(type);
      H5Dclose(ds);
      attrs(p);
    }
  };
  walk("/");
  return out.str();
}

TEST_CASE("a file built in memory and committed holds exactly what the same "
          "writes leave in a file on disk") {
  TempDir dir;
  {
    File f = File::Create(dir / "disk.h5");
    WriteSampleContent(f);
    f.Close();
  }
  {
    AtomicOutput out(dir / "memory.h5");
    File f = File::CreateInMemory(out.temp_path(), 64 << 10);
    CHECK(f.in_memory());
    WriteSampleContent(f);
    const FileImage image = f.CloseToImage();
    CHECK_FALSE(f.is_open());
    // Nothing reached the disk before the commit.
    CHECK(dir.Names() == std::set<std::string>{"disk.h5"});
    out.CommitBytes(image.data(), image.size());
    CHECK(out.committed());
  }
  CHECK(dir.Names() == std::set<std::string>{"disk.h5", "memory.h5"});
  // Same objects at the same addresses: only the objects' timestamps and
  // the checksums over them may differ.
  CHECK(fs::file_size(dir / "memory.h5") == fs::file_size(dir / "disk.h5"));
  const std::string disk = ReaderView(dir / "disk.h5");
  CHECK(disk.find("/masses/floor/position dataset") != std::string::npos);
  CHECK(disk.find("@status") != std::string::npos);
  CHECK(ReaderView(dir / "memory.h5") == disk);
}

TEST_CASE("an in-memory file closed without CloseToImage leaves nothing, and "
          "a file on disk has no image to give") {
  TempDir dir;
  {
    File f = File::CreateInMemory(dir / "gone.h5");
    f.SetAttr("/", "x", 1.0);
    f.Close();
  }
  {
    File f = File::CreateInMemory(dir / "dropped.h5");
    f.WriteArray("a", std::vector<double>{1, 2}, "m", "");
  }
  CHECK(dir.Names().empty());
  File f = File::Create(dir / "disk.h5");
  CHECK_FALSE(f.in_memory());
  CHECK_THAT(ErrorOf([&] { f.CloseToImage(); }),
             Catch::Contains("CreateInMemory"));
}

// --- AtomicOutput ---------------------------------------------------------

TEST_CASE("an AtomicOutput dropped without Commit leaves nothing behind") {
  TempDir dir;
  {
    AtomicOutput out(dir / "c1.h5");
    CHECK(DirName(out.temp_path()) == dir.path());
    CHECK(IsAtomicTempName(fs::path(out.temp_path()).filename().string()));
    File f = File::Create(out.temp_path());
    f.SetAttr("/", "x", 1.0);
    f.Close();
    CHECK(dir.Names().size() == 1);
  }
  CHECK(dir.Names().empty());
}

TEST_CASE("a committed AtomicOutput leaves exactly the final file") {
  TempDir dir;
  const std::string final_path = dir / "c1.h5";
  {
    AtomicOutput out(final_path);
    File f = File::Create(out.temp_path());
    f.SetAttr("/", "x", 2.5);
    f.Close();
    CHECK_FALSE(fs::exists(final_path));
    out.Commit();
    CHECK(out.committed());
    CHECK_THROWS_AS(out.Commit(), std::system_error);
  }
  CHECK(dir.Names() == std::set<std::string>{"c1.h5"});
  CHECK(File::OpenReadOnly(final_path).ReadAttrDouble("/", "x") == 2.5);
}

TEST_CASE("committing an AtomicOutput whose file was never written throws "
          "with the errno text") {
  TempDir dir;
  AtomicOutput out(dir / "c1.h5");
  try {
    out.Commit();
    FAIL("no exception");
  } catch (const std::system_error& e) {
    CHECK(e.code().value() == ENOENT);
    CHECK_THAT(e.what(), Catch::Contains(out.temp_path()) &&
                             Catch::Contains("No such file"));
  }
  CHECK(dir.Names().empty());
}

TEST_CASE("WriteTextAtomically replaces the file and skips identical text") {
  TempDir dir;
  const std::string path = dir / "manifest.json";
  CHECK(WriteTextAtomically(path, "{\"done\": []}\n"));
  CHECK_FALSE(WriteTextAtomically(path, "{\"done\": []}\n"));
  CHECK(WriteTextAtomically(path, "{\"done\": [\"c1\"]}\n"));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str() == "{\"done\": [\"c1\"]}\n");
  CHECK(dir.Names() == std::set<std::string>{"manifest.json"});
  CHECK_THROWS_AS(WriteTextAtomically(dir / "no/dir/m.json", "x"),
                  std::system_error);
  SyncDir(dir.path());
  SyncFile(path);
}

TEST_CASE("RemoveStaleTemps deletes only AtomicOutput temporaries") {
  TempDir dir;
  for (const char* name : {"c1.h5", "c2.h5.tmp-123-0", "c3.h5.tmp-9-17",
                           "notes.tmp-x", "c4.h5.tmp-1-"}) {
    std::ofstream(dir / name) << "x";
  }
  CHECK(RemoveStaleTemps(dir.path()) == 2);
  CHECK(dir.Names() ==
        std::set<std::string>{"c1.h5", "notes.tmp-x", "c4.h5.tmp-1-"});
}

}  // namespace
}  // namespace openkrash::h5
