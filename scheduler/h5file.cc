#include "scheduler/h5file.h"

#include <unistd.h>
#include <libdeflate.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <numeric>
#include <set>
#include <unordered_map>
#include <utility>

namespace openkrash::h5 {

namespace internal {

struct AppendableState {
  Handle dataset;
  std::string file_path;
  std::string path;
  int rank = 1;
  size_t width = 1;
  size_t chunk_rows = 1;
  // `buffer` holds the rows of the chunk that starts at row `chunk_start`
  // (a multiple of chunk_rows): every earlier chunk is complete in the file.
  // Flush() writes the partial chunk but keeps it here, so the next rows
  // complete it and it is written again whole.
  size_t chunk_start = 0;
  size_t buffered_rows = 0;  // Rows in `buffer`.
  bool dirty = false;        // `buffer` has rows the file does not have yet.
  hsize_t extent_rows = 0;   // The dataset's extent along axis 0.
  std::vector<double> buffer;
  // `buffer` shuffled and deflated by Filter(), ready for H5Dwrite_chunk;
  // empty when not filtered or stale (rows appended since).
  std::vector<unsigned char> filtered;
};

// The buffer of an in-memory file, handed to HDF5's core driver through the
// file image callbacks so that it can be taken, not freed, when the file
// closes: the bytes are then exactly those H5Fclose leaves, as on disk.
struct MemoryImage {
  MemoryImage() = default;
  MemoryImage(const MemoryImage&) = delete;
  MemoryImage& operator=(const MemoryImage&) = delete;
  ~MemoryImage() { std::free(bytes); }  // A buffer kept but never taken.
  bool keep = false;       // Set by CloseToImage before H5Fclose.
  char* bytes = nullptr;   // The buffer, once kept.
  size_t allocated = 0;    // Its size (the file is this long or shorter).
};

struct FileState {
  // An in-memory file's buffer (see MemoryImage); declared first, so that it
  // outlives `file` and every handle below.
  MemoryImage image;
  Handle file;
  std::string path;
  bool writable = false;
  bool in_memory = false;  // Core driver without backing store (CreateInMemory).
  // Appendable datasets created through this file, by path, so Close() can
  // flush them and readers can see their buffered rows.
  std::unordered_map<std::string, std::weak_ptr<AppendableState>> appendables;
  // Groups opened or created by writers, by normalized path: a dataset is
  // created in its open parent by its last name, not by a walk from the
  // root, and attributes on these groups need no open. Closed by Close(),
  // dropped by Remove().
  std::unordered_map<std::string, Handle> groups;
  // Properties and types every writer call would otherwise build anew
  // (three to six HDF5 calls each); made on first use.
  Handle lcpl;          // UTF-8 link names
  Handle acpl;          // UTF-8 attribute names
  Handle vlen_string;   // variable-length UTF-8 string
  Handle scalar_space;  // H5S_SCALAR
  Handle no_chunk_cache_dapl;
  Handle plain_dcpl;    // no filters, no timestamps
  Handle string_dxpl;   // small type-conversion buffer (StringDxpl)
  Handle gcpl;          // groups without timestamps
  std::vector<std::pair<std::vector<hsize_t>, Handle>> compressed_dcpls;  // by chunk shape
};

}  // namespace internal

namespace {

using internal::AppendableState;
using internal::FileState;

// Chunks near this size balance compression ratio against partial reads.
constexpr size_t kChunkBytes = 32 * 1024;
// Level 1: shuffled time histories of doubles deflate to ~70 % whatever the
// level (section-drop: 3.70 MB at 1, 3.66 MB at 4, 3.66 MB at 6), while
// level 4 costs 1.6x the compression time of level 1.
constexpr unsigned kDeflateLevel = 1;

// The automatic error printing is a per-thread setting in thread-safe builds.
void Silence() {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

herr_t CollectError(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  auto* descs = static_cast<std::vector<std::string>*>(data);
  if (err->desc != nullptr && err->desc[0] != '\0') {
    descs->emplace_back(err->desc);
  }
  return 0;
}

// HDF5's description of the failure: the outermost (API) entry and, when
// different, the innermost (cause). Clears the stack.
std::string TakeErrorStack() {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, CollectError, &descs);
  H5Eclear2(H5E_DEFAULT);
  if (descs.empty()) return "";
  if (descs.size() == 1 || descs.front() == descs.back()) return descs.front();
  return descs.front() + " (" + descs.back() + ")";
}

// Where a failure happened, for messages.
struct Where {
  const std::string& file;
  const std::string& path;
};

[[noreturn]] void Fail(const Where& where, const std::string& what,
                       bool with_hdf5_detail = true) {
  std::string message = "h5: " + where.file;
  if (!where.path.empty()) message += ":" + where.path;
  message += ": " + what;
  std::string detail = with_hdf5_detail ? TakeErrorStack() : "";
  if (!detail.empty()) message += ": " + detail;
  throw Error(message);
}

hid_t CheckId(hid_t id, const Where& where, const std::string& what) {
  if (id < 0) Fail(where, what);
  return id;
}

void Check(herr_t status, const Where& where, const std::string& what) {
  if (status < 0) Fail(where, what);
}

// Splits "/a/b/c" into {"/a", "/a/b", "/a/b/c"}.
std::vector<std::string> Prefixes(const std::string& normalized) {
  std::vector<std::string> out;
  for (size_t pos = 1; pos <= normalized.size(); ++pos) {
    if (pos == normalized.size() || normalized[pos] == '/') {
      out.push_back(normalized.substr(0, pos));
    }
  }
  return out;
}

// True if the link named by every prefix of `path` exists (the last one may
// dangle).
bool LinkExists(hid_t file, const std::string& path) {
  if (path == "/") return true;
  for (const std::string& prefix : Prefixes(path)) {
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  return true;
}

// Link creation properties: make parent groups, UTF-8 names.
Handle MakeLcpl(const Where& where) {
  Handle lcpl(CheckId(H5Pcreate(H5P_LINK_CREATE), where, "H5Pcreate"));
  Check(H5Pset_create_intermediate_group(lcpl.get(), 1), where,
        "cannot set intermediate group creation");
  Check(H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8), where,
        "cannot set link encoding");
  return lcpl;
}

Handle VlenStringType(const Where& where) {
  Handle type(CheckId(H5Tcopy(H5T_C_S1), where, "H5Tcopy"));
  Check(H5Tset_size(type.get(), H5T_VARIABLE), where, "H5Tset_size");
  Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), where, "H5Tset_cset");
  return type;
}

Handle FixedStringType(size_t size, const Where& where) {
  Handle type(CheckId(H5Tcopy(H5T_C_S1), where, "H5Tcopy"));
  Check(H5Tset_size(type.get(), size), where, "H5Tset_size");
  Check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), where, "H5Tset_strpad");
  Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), where, "H5Tset_cset");
  return type;
}

Handle SimpleSpace(const std::vector<hsize_t>& dims, const Where& where) {
  if (dims.empty()) {
    return Handle(CheckId(H5Screate(H5S_SCALAR), where, "H5Screate"));
  }
  return Handle(CheckId(
      H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
      where, "H5Screate_simple"));
}

// Chunk shape of at most about kChunkBytes: trailing dimensions whole,
// leading ones cut first, and the dimension that is cut spread evenly over
// its chunks (so the last one is not mostly padding).
std::vector<hsize_t> ChunkDims(const std::vector<hsize_t>& dims,
                               size_t element_bytes) {
  std::vector<hsize_t> chunk(dims.size());
  for (size_t k = 0; k < dims.size(); ++k) chunk[k] = std::max<hsize_t>(1, dims[k]);
  for (size_t k = 0; k < chunk.size(); ++k) {
    hsize_t bytes = element_bytes;
    for (hsize_t c : chunk) bytes *= c;
    if (bytes <= kChunkBytes) break;
    hsize_t rest = bytes / chunk[k];  // Bytes of one slab along k.
    const hsize_t most = std::max<hsize_t>(1, kChunkBytes / rest);
    const hsize_t n = (chunk[k] + most - 1) / most;
    chunk[k] = (chunk[k] + n - 1) / n;
  }
  return chunk;
}

// Objects are created without HDF5's access/modification/change/birth
// times in their headers: those are the only bytes that made two runs of
// the same case differ, and nobody reads them (the run's own provenance is
// in its attributes). Same input, same file, byte for byte.
void NoTimestamps(hid_t ocpl, const Where& where) {
  Check(H5Pset_obj_track_times(ocpl, 0), where, "cannot turn off object timestamps");
}

// Chunked, shuffled, deflated dataset creation properties.
Handle CompressedDcpl(const std::vector<hsize_t>& chunk, const Where& where) {
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) {
    Fail(where, "the HDF5 library has no deflate filter");
  }
  Handle dcpl(CheckId(H5Pcreate(H5P_DATASET_CREATE), where, "H5Pcreate"));
  Check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()),
        where, "cannot set chunking");
  Check(H5Pset_shuffle(dcpl.get()), where, "cannot set shuffle");
  Check(H5Pset_deflate(dcpl.get(), kDeflateLevel), where, "cannot set deflate");
  NoTimestamps(dcpl.get(), where);
  return dcpl;
}

Handle OpenObject(hid_t file, const Where& where) {
  return Handle(CheckId(H5Oopen(file, where.path.c_str(), H5P_DEFAULT), where,
                        "cannot open object"));
}

Handle OpenDataset(hid_t file, const Where& where) {
  return Handle(CheckId(H5Dopen2(file, where.path.c_str(), H5P_DEFAULT), where,
                        "cannot open dataset"));
}

hsize_t Product(const std::vector<hsize_t>& dims) {
  return std::accumulate(dims.begin(), dims.end(), hsize_t{1},
                         std::multiplies<hsize_t>());
}

// --- Reused properties ------------------------------------------------------
//
// Each of these would cost three to six HDF5 calls (each taking the library's
// global lock) if made per dataset or attribute; a File makes them once.

// A property list of class `cls` with UTF-8 names, made once into `slot`.
hid_t Utf8Plist(Handle& slot, hid_t cls, const Where& where, const char* what) {
  if (!slot.valid()) {
    Handle plist(CheckId(H5Pcreate(cls), where, "H5Pcreate"));
    Check(H5Pset_char_encoding(plist.get(), H5T_CSET_UTF8), where, what);
    slot = std::move(plist);
  }
  return slot.get();
}

hid_t Lcpl(FileState& s, const Where& where) {
  return Utf8Plist(s.lcpl, H5P_LINK_CREATE, where, "cannot set link encoding");
}

hid_t Acpl(FileState& s, const Where& where) {
  return Utf8Plist(s.acpl, H5P_ATTRIBUTE_CREATE, where, "cannot set attribute name encoding");
}

hid_t VlenString(FileState& s, const Where& where) {
  if (!s.vlen_string.valid()) s.vlen_string = VlenStringType(where);
  return s.vlen_string.get();
}

hid_t ScalarSpace(FileState& s, const Where& where) {
  if (!s.scalar_space.valid()) s.scalar_space = SimpleSpace({}, where);
  return s.scalar_space.get();
}

// Every chunk of an appendable series is written whole, once: a chunk cache
// would only hold memory.
hid_t NoChunkCacheDapl(FileState& s, const Where& where) {
  if (!s.no_chunk_cache_dapl.valid()) {
    Handle dapl(CheckId(H5Pcreate(H5P_DATASET_ACCESS), where, "H5Pcreate"));
    Check(H5Pset_chunk_cache(dapl.get(), H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 0,
                             H5D_CHUNK_CACHE_W0_DEFAULT),
          where, "cannot set chunk cache");
    s.no_chunk_cache_dapl = std::move(dapl);
  }
  return s.no_chunk_cache_dapl.get();
}

// Creation properties without timestamps (NoTimestamps), made once.
hid_t PlainCreation(Handle& slot, hid_t cls, const Where& where) {
  if (!slot.valid()) {
    Handle plist(CheckId(H5Pcreate(cls), where, "H5Pcreate"));
    NoTimestamps(plist.get(), where);
    slot = std::move(plist);
  }
  return slot.get();
}

// Transfer properties for writing variable-length strings. Every H5Dwrite
// that converts types allocates and zeroes its conversion buffer, 1 MiB by
// default, however few the elements: for the model text of each case that
// was 5 % of a small case's time, spent under HDF5's lock. 64 KiB holds
// 4096 string pointers; longer lists are converted in strips.
hid_t StringDxpl(FileState& s, const Where& where) {
  if (!s.string_dxpl.valid()) {
    Handle plist(CheckId(H5Pcreate(H5P_DATASET_XFER), where, "H5Pcreate"));
    Check(H5Pset_buffer(plist.get(), 64 * 1024, nullptr, nullptr), where,
          "cannot set the conversion buffer");
    s.string_dxpl = std::move(plist);
  }
  return s.string_dxpl.get();
}

hid_t CompressedDcpl(FileState& s, const std::vector<hsize_t>& chunk,
                     const Where& where) {
  for (const auto& [shape, dcpl] : s.compressed_dcpls) {
    if (shape == chunk) return dcpl.get();
  }
  s.compressed_dcpls.emplace_back(chunk, CompressedDcpl(chunk, where));
  return s.compressed_dcpls.back().second.get();
}

// Creates attribute `name` on `obj` and writes it. `replace`: an existing
// attribute of that name is deleted first; false for objects just created,
// which have none (saves a lookup).
void WriteAttrRaw(FileState& s, hid_t obj, const std::string& name,
                  hid_t file_type, hid_t mem_type,
                  const std::vector<hsize_t>& dims, const void* data,
                  bool replace, const Where& where) {
  const auto what = [&] { return "attribute \"" + name + "\""; };
  if (replace) {
    htri_t exists = H5Aexists(obj, name.c_str());
    if (exists < 0) Fail(where, "cannot query " + what());
    if (exists > 0 && H5Adelete(obj, name.c_str()) < 0) {
      Fail(where, "cannot replace " + what());
    }
  }
  Handle owned_space;
  hid_t space = ScalarSpace(s, where);
  if (!dims.empty()) {
    owned_space = SimpleSpace(dims, where);
    space = owned_space.get();
  }
  hid_t id = H5Acreate2(obj, name.c_str(), file_type, space, Acpl(s, where),
                        H5P_DEFAULT);
  if (id < 0) Fail(where, "cannot create " + what());
  Handle attr(id);
  // An empty array attribute has nothing to write (and HDF5 refuses null).
  if (Product(dims) == 0) return;
  if (H5Awrite(attr.get(), mem_type, data) < 0) {
    Fail(where, "cannot write " + what());
  }
}

void WriteStringAttrs(FileState& s, hid_t obj, const std::string& name,
                      const std::vector<std::string>& values, bool scalar,
                      bool replace, const Where& where) {
  const hid_t type = VlenString(s, where);
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& v : values) ptrs.push_back(v.c_str());
  std::vector<hsize_t> dims;
  if (!scalar) dims.push_back(values.size());
  WriteAttrRaw(s, obj, name, type, type, dims, ptrs.data(), replace, where);
}

void WriteStringAttr(FileState& s, hid_t obj, const std::string& name,
                     std::string_view value, bool replace, const Where& where) {
  const hid_t type = VlenString(s, where);
  const std::string owned(value);
  const char* ptr = owned.c_str();
  WriteAttrRaw(s, obj, name, type, type, {}, &ptr, replace, where);
}

// The attributes of a dataset just created.
void WriteUnitsAndDescription(FileState& s, hid_t obj, const std::string& units,
                              const std::string& description,
                              const Where& where) {
  WriteStringAttr(s, obj, "units", units, false, where);
  if (!description.empty()) {
    WriteStringAttr(s, obj, "description", description, false, where);
  }
}

// --- Groups held open by writers -------------------------------------------

// "/a/b/c" -> {"/a/b", "c"}; "/a" -> {"/", "a"}.
std::pair<std::string, std::string> SplitParent(const std::string& p) {
  const size_t slash = p.find_last_of('/');
  return {slash == 0 ? std::string("/") : p.substr(0, slash),
          p.substr(slash + 1)};
}

// The open group at normalized path `p`, from the File's cache, else opened
// or (with `create`) created level by level. Returns -1, with no error, if a
// level is missing and `create` is false.
hid_t CachedGroup(FileState& s, const std::string& p, bool create) {
  if (auto it = s.groups.find(p); it != s.groups.end()) return it->second.get();
  const Where where{s.path, p};
  Handle group;
  if (p == "/") {
    group.reset(CheckId(H5Gopen2(s.file.get(), "/", H5P_DEFAULT), where,
                        "cannot open group"));
  } else {
    const auto [parent_path, name] = SplitParent(p);
    const hid_t parent = CachedGroup(s, parent_path, create);
    if (parent < 0) return -1;
    htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
    if (exists < 0) Fail(where, "cannot query link");
    if (exists > 0) {
      group.reset(CheckId(H5Oopen(parent, name.c_str(), H5P_DEFAULT), where,
                          "cannot open object"));
      if (H5Iget_type(group.get()) != H5I_GROUP) {
        Fail(where, "exists and is not a group", false);
      }
    } else if (create) {
      group.reset(CheckId(H5Gcreate2(parent, name.c_str(), Lcpl(s, where),
                                     PlainCreation(s.gcpl, H5P_GROUP_CREATE, where),
                                     H5P_DEFAULT),
                          where, "cannot create group"));
    } else {
      return -1;
    }
  }
  return s.groups.emplace(p, std::move(group)).first->second.get();
}

// An object to put attributes on: a group or dataset this File holds open,
// else opened by path for the call.
class AttrTarget {
 public:
  AttrTarget(FileState& s, const std::string& p) {
    if (auto it = s.groups.find(p); it != s.groups.end()) {
      id_ = it->second.get();
      return;
    }
    if (auto it = s.appendables.find(p); it != s.appendables.end()) {
      if (auto a = it->second.lock(); a && a->dataset.valid()) {
        id_ = a->dataset.get();
        return;
      }
    }
    owned_ = OpenObject(s.file.get(), Where{s.path, p});
    id_ = owned_.get();
  }
  hid_t id() const { return id_; }

 private:
  Handle owned_;
  hid_t id_ = -1;
};

std::vector<hsize_t> SpaceDims(hid_t space, const Where& where) {
  int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) Fail(where, "cannot read dataspace");
  std::vector<hsize_t> dims(rank);
  if (rank > 0) {
    Check(H5Sget_simple_extent_dims(space, dims.data(), nullptr), where,
          "cannot read dataspace");
  }
  return dims;
}

// Elements in a dataspace (0 for a null dataspace).
hsize_t SpaceCount(hid_t space, const Where& where) {
  hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) Fail(where, "cannot read dataspace");
  return static_cast<hsize_t>(n);
}

void ReclaimVlen(hid_t type, hid_t space, void* buffer) {
#if H5_VERSION_GE(1, 12, 0)
  H5Treclaim(type, space, H5P_DEFAULT, buffer);
#else
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, buffer);
#endif
}

// Fixed-length HDF5 strings end at the first NUL (null-terminated or padded).
std::string FromFixed(const char* p, size_t size) {
  const void* nul = std::memchr(p, '\0', size);
  return std::string(
      p, nul ? static_cast<size_t>(static_cast<const char*>(nul) - p) : size);
}

// Decodes `n` strings of file type `type` read by `read(mem_type, buffer)`.
template <typename ReadFn>
std::vector<std::string> ReadStringElements(hid_t type, hid_t space, size_t n,
                                            const Where& where,
                                            const std::string& what,
                                            ReadFn read) {
  if (H5Tget_class(type) != H5T_STRING) Fail(where, what + " is not a string", false);
  // Same character set and padding as stored: HDF5 does not convert csets.
  Handle mem(CheckId(H5Tcopy(type), where, "H5Tcopy"));
  std::vector<std::string> out;
  out.reserve(n);
  htri_t variable = H5Tis_variable_str(type);
  Check(variable, where, "cannot inspect " + what);
  if (variable > 0) {
    std::vector<char*> ptrs(n, nullptr);
    if (n > 0) {
      Check(read(mem.get(), ptrs.data()), where, "cannot read " + what);
    }
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    if (n > 0) ReclaimVlen(mem.get(), space, ptrs.data());
  } else {
    size_t size = H5Tget_size(type);
    std::vector<char> bytes(n * size);
    if (n > 0) {
      Check(read(mem.get(), bytes.data()), where, "cannot read " + what);
    }
    for (size_t k = 0; k < n; ++k) out.push_back(FromFixed(&bytes[k * size], size));
  }
  return out;
}

bool IsNumeric(hid_t type) {
  H5T_class_t c = H5Tget_class(type);
  return c == H5T_FLOAT || c == H5T_INTEGER;
}

// --- Chunk filtering outside HDF5 ------------------------------------------
//
// Debian's thread-safe libhdf5 holds one global lock for the whole of every
// API call, including the filter pipeline inside H5Dwrite, so threads writing
// their own files would take turns compressing. Chunks of 8-byte numbers are
// therefore shuffled and deflated here, exactly as HDF5's filters would do
// it, and handed to H5Dwrite_chunk already filtered; the dataset creation
// properties still declare shuffle + deflate (CompressedDcpl), so every
// reader decodes them through the normal pipeline.
//
// * Shuffle (H5Z_filter_shuffle, element size = the file type's size, 8):
//   byte i of element j goes to offset i * n + j for n elements.
// * Deflate (H5Z_filter_deflate): libdeflate at the dataset's level, in
//   zlib format (header + Adler-32) as HDF5's filter writes and reads it.
//   Like HDF5 1.10 we keep the deflated chunk even when it is a few bytes
//   larger than the raw one (incompressible data: stored blocks), so every
//   chunk has filter mask 0.
// * A chunk is always full-size: rows past the data are zeros; readers see
//   only the dataset extent.

#if !H5_VERSION_GE(1, 10, 3)
#error "H5Dwrite_chunk needs HDF5 1.10.3 or newer"
#endif

// The bytes of the file types (IEEE F64LE, STD I64LE) are the native bytes.
static_assert(std::endian::native == std::endian::little,
              "filtered chunks assume a little-endian host");
static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559);

constexpr size_t kElementBytes = 8;

// A libdeflate compressor kept for a thread's lifetime (its state is
// allocated once, not per chunk).
struct DeflateCompressor {
  libdeflate_compressor* c = nullptr;
  ~DeflateCompressor() {
    if (c) libdeflate_free_compressor(c);
  }
};

// One filtered chunk, valid until the next FilterChunk on this thread.
struct FilteredChunk {
  const void* data;
  size_t bytes;
  uint32_t filter_mask;
};

// Bits of information per byte (order-0 entropy) of `n` > 0 bytes, from
// their histogram; c log2 c comes from a table for counts up to
// kMaxPlaneBytes (a byte plane of the largest chunk).
constexpr size_t kMaxPlaneBytes = 64 * 1024 / kElementBytes;
double ByteEntropy(const unsigned char* p, size_t n) {
  static const std::vector<double> c_log2_c = [] {
    std::vector<double> t(kMaxPlaneBytes + 1, 0.0);
    for (size_t c = 1; c < t.size(); ++c) t[c] = c * std::log2(static_cast<double>(c));
    return t;
  }();
  // Four histograms: consecutive equal bytes would otherwise wait on one
  // counter.
  uint32_t h[4][256] = {};
  size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    ++h[0][p[j]];
    ++h[1][p[j + 1]];
    ++h[2][p[j + 2]];
    ++h[3][p[j + 3]];
  }
  for (; j < n; ++j) ++h[0][p[j]];
  double sum = 0;
  for (int b = 0; b < 256; ++b) sum += c_log2_c[h[0][b] + h[1][b] + h[2][b] + h[3][b]];
  return std::log2(static_cast<double>(n)) - sum / static_cast<double>(n);
}

// A byte plane above this entropy is stored, not deflated: Huffman coding
// could save at most 1 - H/8 = 6 % of it, and matches in the low mantissa
// bytes of changing values are rare, so deflating it costs time for a few
// bytes. 7.5 was measured on the section-drop case's chunks: 37 % less
// filter time than deflating everything, and 1 % smaller files (7.0 and
// 7.8 give the same sizes within 0.1 %).
constexpr double kStoredPlaneEntropy = 7.5;

// Shuffles and deflates a chunk of `chunk_elements` 8-byte elements whose
// first `elements` are at `src` and the rest are zero. Runs without any HDF5
// call, hence outside HDF5's lock.
//
// The output is one zlib stream (RFC 1950/1951), which HDF5's deflate
// filter (zlib's inflate) decodes like any other: after shuffling, the
// chunk is 8 byte planes, least significant byte first. The leading planes
// that look random (kStoredPlaneEntropy; mantissa bytes of changing values)
// go into one stored block; libdeflate compresses the rest (sign, exponent
// and high mantissa bytes, and whole planes of zeros or repeats) as the
// final blocks. Deflate blocks need not be compressed, and a compressed
// block need not refer back into the stored one, so the two concatenate
// into a valid stream; the Adler-32 covers the whole chunk.
FilteredChunk FilterChunk(const void* src, size_t elements,
                          size_t chunk_elements, const Where& where) {
  thread_local std::vector<unsigned char> shuffled;
  thread_local std::vector<unsigned char> compressed;
  const size_t nbytes = chunk_elements * kElementBytes;
  shuffled.resize(nbytes);
  const auto* in = static_cast<const unsigned char*>(src);
  if (chunk_elements > 1) {
    unsigned char* out = shuffled.data();
    for (size_t i = 0; i < kElementBytes; ++i) {
      const unsigned char* p = in + i;
      for (size_t j = 0; j < elements; ++j, p += kElementBytes) *out++ = *p;
      std::memset(out, 0, chunk_elements - elements);
      out += chunk_elements - elements;
    }
  } else {
    // HDF5 leaves a single element as it is.
    std::memset(shuffled.data(), 0, nbytes);
    std::memcpy(shuffled.data(), in, elements * kElementBytes);
  }
  // Planes to store: only with a plane per element byte (shuffled, not a
  // single element) and a stored block big enough to hold them (65535).
  size_t stored_planes = 0;
  if (chunk_elements > 1 && chunk_elements <= kMaxPlaneBytes &&
      nbytes <= 0xFFFF)
    while (stored_planes < kElementBytes &&
           ByteEntropy(shuffled.data() + stored_planes * chunk_elements, chunk_elements) >
               kStoredPlaneEntropy)
      ++stored_planes;
  const size_t stored_bytes = stored_planes * chunk_elements;

  // libdeflate (about 2.7x zlib's speed on these chunks: compression is
  // most of the cost of writing a case).
  thread_local DeflateCompressor comp;
  if (!comp.c) {
    comp.c = libdeflate_alloc_compressor(static_cast<int>(kDeflateLevel));
    if (!comp.c) Fail(where, "cannot allocate a deflate compressor", false);
  }
  const size_t rest = nbytes - stored_bytes;
  compressed.resize(2 + 5 + stored_bytes + libdeflate_deflate_compress_bound(comp.c, rest) + 4);
  unsigned char* w = compressed.data();
  // zlib header: deflate, 32 KiB window, "fastest" level, no dictionary
  // (0x7801, a multiple of 31 as RFC 1950 requires).
  *w++ = 0x78;
  *w++ = 0x01;
  if (stored_bytes > 0) {
    // Stored block: BFINAL (last block only when nothing follows), BTYPE
    // 00, padding to the byte, then LEN and its complement, little-endian.
    *w++ = rest == 0 ? 1 : 0;
    const auto len = static_cast<uint16_t>(stored_bytes);
    const auto nlen = static_cast<uint16_t>(~len);
    *w++ = static_cast<unsigned char>(len & 0xFF);
    *w++ = static_cast<unsigned char>(len >> 8);
    *w++ = static_cast<unsigned char>(nlen & 0xFF);
    *w++ = static_cast<unsigned char>(nlen >> 8);
    std::memcpy(w, shuffled.data(), stored_bytes);
    w += stored_bytes;
  }
  if (rest > 0) {
    const size_t room = compressed.size() - static_cast<size_t>(w - compressed.data()) - 4;
    const size_t n = libdeflate_deflate_compress(comp.c, shuffled.data() + stored_bytes, rest,
                                                 w, room);
    if (n == 0) Fail(where, "deflate failed: output larger than its bound", false);
    w += n;
  }
  const uint32_t adler = libdeflate_adler32(1, shuffled.data(), nbytes);
  for (int shift = 24; shift >= 0; shift -= 8) *w++ = static_cast<unsigned char>(adler >> shift);
  return {compressed.data(), static_cast<size_t>(w - compressed.data()), 0};
}

// Hands one filtered chunk of whole rows to HDF5: `first_row` is a multiple
// of the dataset's chunk rows and the chunk lies inside its extent.
void WriteChunkBytes(hid_t dataset, const FilteredChunk& c, hsize_t first_row,
                     const Where& where) {
  // Offsets past axis 0 stay zero: chunks span whole rows.
  hsize_t offset[H5S_MAX_RANK] = {first_row};
  Check(H5Dwrite_chunk(dataset, H5P_DEFAULT, c.filter_mask, offset, c.bytes,
                       c.data),
        where, "cannot write chunk");
}

// Writes `nrows` rows of an appendable dataset, filtered as `c`, as its
// current chunk, growing the extent to cover them.
void WriteAppendableChunk(AppendableState& s, const FilteredChunk& c,
                          size_t nrows) {
  const Where where{s.file_path, s.path};
  const hsize_t end = s.chunk_start + nrows;
  if (end > s.extent_rows) {
    hsize_t extent[2] = {end, s.width};
    Check(H5Dset_extent(s.dataset.get(), extent), where,
          "cannot extend dataset");
    s.extent_rows = end;
  }
  WriteChunkBytes(s.dataset.get(), c, s.chunk_start, where);
}

FilteredChunk FilterRows(const AppendableState& s, const double* rows,
                         size_t nrows) {
  return FilterChunk(rows, nrows * s.width, s.chunk_rows * s.width,
                     Where{s.file_path, s.path});
}

// Writes the buffered rows of an appendable dataset to the file, filtered
// now unless Filter() already did.
void WriteBuffered(AppendableState& s) {
  if (!s.dirty || s.buffered_rows == 0) return;
  const FilteredChunk c =
      s.filtered.empty()
          ? FilterRows(s, s.buffer.data(), s.buffered_rows)
          : FilteredChunk{s.filtered.data(), s.filtered.size(), 0};
  WriteAppendableChunk(s, c, s.buffered_rows);
  s.filtered = std::vector<unsigned char>();
  s.dirty = false;
  if (s.buffered_rows == s.chunk_rows) {
    s.chunk_start += s.chunk_rows;
    s.buffered_rows = 0;
    s.buffer.clear();
  }
}

void CloseAppendable(AppendableState& s) {
  if (!s.dataset.valid()) return;
  WriteBuffered(s);
  const Where where{s.file_path, s.path};
  Check(H5Dclose(s.dataset.release()), where, "cannot close dataset");
  s.buffer = std::vector<double>();
}

AppendableState& OpenState(const std::shared_ptr<AppendableState>& state) {
  Silence();
  if (!state || !state->dataset.valid()) {
    throw Error("h5: " + (state ? state->file_path + ":" + state->path
                                : std::string("(empty AppendableDataset)")) +
                ": appendable dataset is closed");
  }
  return *state;
}

}  // namespace

// --- Batch ---------------------------------------------------------------

namespace {
std::mutex batch_mutex;
thread_local int batch_depth = 0;
}  // namespace

Batch::Batch() {
  if (batch_depth++ == 0) batch_mutex.lock();
}

Batch::~Batch() {
  if (--batch_depth == 0) batch_mutex.unlock();
}

// --- Handle --------------------------------------------------------------

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) reset(other.release());
  return *this;
}

void Handle::reset(hid_t id) {
  if (id_ >= 0) {
    Silence();
    switch (H5Iget_type(id_)) {
      case H5I_FILE: H5Fclose(id_); break;
      case H5I_GROUP: H5Gclose(id_); break;
      case H5I_DATASET: H5Dclose(id_); break;
      case H5I_DATASPACE: H5Sclose(id_); break;
      case H5I_DATATYPE: H5Tclose(id_); break;
      case H5I_ATTR: H5Aclose(id_); break;
      case H5I_GENPROP_LST: H5Pclose(id_); break;
      case H5I_ERROR_STACK: H5Eclose_stack(id_); break;
      default: H5Eclear2(H5E_DEFAULT); break;
    }
  }
  id_ = id;
}

std::string NormalizePath(std::string_view path) {
  std::string out = "/";
  size_t pos = 0;
  while (pos < path.size()) {
    size_t end = path.find('/', pos);
    if (end == std::string_view::npos) end = path.size();
    std::string_view part = path.substr(pos, end - pos);
    if (!part.empty() && part != ".") {
      if (out.size() > 1) out += '/';
      out += part;
    }
    pos = end + 1;
  }
  return out;
}

int Table::Find(std::string_view name) const {
  for (size_t k = 0; k < columns.size(); ++k) {
    if (columns[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

// --- AppendableDataset ---------------------------------------------------

AppendableDataset& AppendableDataset::operator=(
    AppendableDataset&& other) noexcept {
  if (this != &other) {
    if (state_) {
      try {
        CloseAppendable(*state_);
      } catch (...) {
      }
    }
    state_ = std::move(other.state_);
  }
  return *this;
}

AppendableDataset::~AppendableDataset() {
  if (!state_) return;
  try {
    CloseAppendable(*state_);
  } catch (...) {
    // Destructors cannot report; Close() does.
  }
}

void AppendableDataset::Append(const double* rows, size_t nrows) {
  AppendableState& s = OpenState(state_);
  while (nrows > 0) {
    // Whole chunks straight from the caller's memory when nothing is pending.
    if (s.buffered_rows == 0 && nrows >= s.chunk_rows) {
      WriteAppendableChunk(s, FilterRows(s, rows, s.chunk_rows), s.chunk_rows);
      s.chunk_start += s.chunk_rows;
      rows += s.chunk_rows * s.width;
      nrows -= s.chunk_rows;
      continue;
    }
    const size_t take = std::min(nrows, s.chunk_rows - s.buffered_rows);
    if (!s.filtered.empty()) s.filtered.clear();  // stale now
    s.buffer.insert(s.buffer.end(), rows, rows + take * s.width);
    s.buffered_rows += take;
    s.dirty = true;
    rows += take * s.width;
    nrows -= take;
    if (s.buffered_rows == s.chunk_rows) WriteBuffered(s);
  }
}

void AppendableDataset::Append(const std::vector<double>& row) {
  AppendableState& s = OpenState(state_);
  if (row.size() != s.width) {
    throw Error("h5: " + s.file_path + ":" + s.path + ": row of " +
                std::to_string(row.size()) + " values, dataset width is " +
                std::to_string(s.width));
  }
  Append(row.data(), 1);
}

void AppendableDataset::Append(double value) {
  AppendableState& s = OpenState(state_);
  if (s.width != 1) {
    throw Error("h5: " + s.file_path + ":" + s.path +
                ": one value appended to a dataset of width " +
                std::to_string(s.width));
  }
  Append(&value, 1);
}

void AppendableDataset::Flush() { WriteBuffered(OpenState(state_)); }

void AppendableDataset::Filter() {
  AppendableState& s = OpenState(state_);
  if (!s.dirty || s.buffered_rows == 0 || !s.filtered.empty()) return;
  const FilteredChunk c = FilterRows(s, s.buffer.data(), s.buffered_rows);
  const auto* bytes = static_cast<const unsigned char*>(c.data);
  s.filtered.assign(bytes, bytes + c.bytes);
}

void AppendableDataset::Close() {
  if (state_) {
    Silence();
    CloseAppendable(*state_);
  }
}

bool AppendableDataset::is_open() const {
  return state_ && state_->dataset.valid();
}
size_t AppendableDataset::width() const { return state_ ? state_->width : 0; }
size_t AppendableDataset::rows() const {
  return state_ ? state_->chunk_start + state_->buffered_rows : 0;
}
size_t AppendableDataset::chunk_rows() const {
  return state_ ? state_->chunk_rows : 0;
}
const std::string& AppendableDataset::path() const {
  static const std::string kEmpty;
  return state_ ? state_->path : kEmpty;
}

// --- File: open and close ------------------------------------------------

File::File(File&&) noexcept = default;

File& File::operator=(File&& other) noexcept {
  if (this != &other) {
    try {
      Close();
    } catch (...) {
    }
    state_ = std::move(other.state_);
  }
  return *this;
}

File::~File() {
  try {
    Close();
  } catch (...) {
    // Destructors cannot report; Close() does.
  }
}

namespace {

// The root group, like every object, without timestamps.
Handle FileCreation(const Where& where) {
  Handle fcpl(CheckId(H5Pcreate(H5P_FILE_CREATE), where, "H5Pcreate"));
  NoTimestamps(fcpl.get(), where);
  return fcpl;
}

Handle FileAccess(const Where& where, H5F_libver_t high) {
  Handle fapl(CheckId(H5Pcreate(H5P_FILE_ACCESS), where, "H5Pcreate"));
  Check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, high), where,
        "cannot set format version bounds");
  return fapl;
}

// Closes the groups writers held open and the reused properties, before the
// file itself (open groups would keep it open).
void ReleaseCached(FileState& s) {
  s.groups.clear();
  s.compressed_dcpls.clear();
  s.lcpl.reset();
  s.acpl.reset();
  s.vlen_string.reset();
  s.scalar_space.reset();
  s.no_chunk_cache_dapl.reset();
  s.plain_dcpl.reset();
  s.gcpl.reset();
}

// A clearer message than HDF5's when the file is not there at all.
void RequireReadable(const std::string& path, const std::string& what) {
  if (::access(path.c_str(), R_OK) != 0) {
    throw Error("h5: " + path + ": " + what + ": " + std::strerror(errno));
  }
}

}  // namespace

File File::Create(const std::string& path) {
  Silence();
  const std::string root;
  const Where where{path, root};
  Handle fapl = FileAccess(where, H5F_LIBVER_V18);
  auto state = std::make_shared<FileState>();
  state->file.reset(CheckId(
      H5Fcreate(path.c_str(), H5F_ACC_TRUNC, FileCreation(where).get(), fapl.get()), where,
      "cannot create file"));
  state->path = path;
  state->writable = true;
  return File(std::move(state));
}

File File::CreateInMemory(const std::string& name, size_t size_hint) {
  Silence();
  const std::string root;
  const Where where{name, root};
  Handle fapl = FileAccess(where, H5F_LIBVER_V18);
  // The image grows by whole increments (realloc + zero fill): one increment
  // of about the expected size avoids repeated copies of a growing image.
  constexpr size_t kMiB = size_t{1} << 20;
  const size_t increment = std::max(kMiB, (size_hint + kMiB - 1) / kMiB * kMiB);
  Check(H5Pset_fapl_core(fapl.get(), increment, /*backing_store=*/0), where,
        "cannot select the in-memory driver");
  // Closing closes every object still open in the file, so the buffer's
  // fate is settled inside H5Fclose, while FileState is alive.
  Check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), where,
        "cannot set the close degree");
  auto state = std::make_shared<FileState>();
  H5FD_file_image_callbacks_t callbacks = {
      [](size_t size, H5FD_file_image_op_t, void* udata) -> void* {
        void* p = std::malloc(size);
        if (p) static_cast<internal::MemoryImage*>(udata)->allocated = size;
        return p;
      },
      [](void* dest, const void* src, size_t size, H5FD_file_image_op_t,
         void*) -> void* { return std::memcpy(dest, src, size); },
      [](void* ptr, size_t size, H5FD_file_image_op_t, void* udata) -> void* {
        void* p = std::realloc(ptr, size);
        if (p) static_cast<internal::MemoryImage*>(udata)->allocated = size;
        return p;
      },
      [](void* ptr, H5FD_file_image_op_t op, void* udata) -> herr_t {
        auto* image = static_cast<internal::MemoryImage*>(udata);
        if (op == H5FD_FILE_IMAGE_OP_FILE_CLOSE && image->keep) {
          image->bytes = static_cast<char*>(ptr);
        } else {
          std::free(ptr);
        }
        return 0;
      },
      [](void* udata) -> void* { return udata; },
      [](void*) -> herr_t { return 0; },
      &state->image};
  Check(H5Pset_file_image_callbacks(fapl.get(), &callbacks), where,
        "cannot set the file image callbacks");
  state->file.reset(CheckId(
      H5Fcreate(name.c_str(), H5F_ACC_TRUNC, FileCreation(where).get(), fapl.get()), where,
      "cannot create file in memory"));
  state->path = name;
  state->writable = true;
  state->in_memory = true;
  return File(std::move(state));
}

File File::OpenReadOnly(const std::string& path) {
  Silence();
  RequireReadable(path, "cannot open for reading");
  const std::string root;
  const Where where{path, root};
  auto state = std::make_shared<FileState>();
  state->file.reset(CheckId(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT),
                            where, "cannot open for reading"));
  state->path = path;
  return File(std::move(state));
}

File File::OpenReadWrite(const std::string& path) {
  Silence();
  RequireReadable(path, "cannot open for writing");
  const std::string root;
  const Where where{path, root};
  Handle fapl = FileAccess(where, H5F_LIBVER_LATEST);
  auto state = std::make_shared<FileState>();
  state->file.reset(CheckId(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()),
                            where, "cannot open for writing"));
  state->path = path;
  state->writable = true;
  return File(std::move(state));
}

void File::Close() {
  if (!state_ || !state_->file.valid()) return;
  Silence();
  FileState& s = *state_;
  std::string first_error;
  for (auto& [path, weak] : s.appendables) {
    if (auto a = weak.lock()) {
      try {
        CloseAppendable(*a);
      } catch (const Error& e) {
        if (first_error.empty()) first_error = e.what();
      }
    }
  }
  s.appendables.clear();
  ReleaseCached(s);
  if (H5Fclose(s.file.release()) < 0 && first_error.empty()) {
    first_error = "h5: " + s.path + ": cannot close file: " + TakeErrorStack();
  }
  if (!first_error.empty()) throw Error(first_error);
}

FileImage File::CloseToImage() {
  FileState& s = state();
  const std::string root;
  const Where where{s.path, root};
  if (!s.in_memory) {
    Fail(where, "CloseToImage needs a file made by CreateInMemory", false);
  }
  for (auto& [path, weak] : s.appendables) {
    if (auto a = weak.lock()) CloseAppendable(*a);
  }
  s.appendables.clear();
  ReleaseCached(s);
  // (H5Fget_file_image is no use here: HDF5 1.10 zeroes the superblock's
  // status flags in its copy without updating the checksum.)
  s.image.keep = true;
  Check(H5Fclose(s.file.release()), where, "cannot close file");
  FileImage image;
  image.bytes_.reset(std::exchange(s.image.bytes, nullptr));
  if (!image.bytes_) Fail(where, "the in-memory file left no image", false);
  // The file ends at the end-of-file address of its superblock (version 2,
  // as the [v18, v18] bounds make it: signature, version, offset and length
  // sizes, flags, then base, extension and end-of-file addresses).
  const auto* b = reinterpret_cast<const unsigned char*>(image.bytes_.get());
  static constexpr unsigned char kSignature[8] = {0x89, 'H',  'D',  'F',
                                                  '\r', '\n', 0x1a, '\n'};
  if (s.image.allocated < 48 || std::memcmp(b, kSignature, 8) != 0 ||
      b[8] < 2 || b[9] != 8) {
    Fail(where, "the in-memory file does not start with a version 2 superblock",
         false);
  }
  uint64_t base = 0, eof = 0;
  for (int k = 7; k >= 0; --k) {
    base = base << 8 | b[12 + k];
    eof = eof << 8 | b[28 + k];
  }
  if (base != 0 || eof > s.image.allocated) {
    Fail(where, "the in-memory file's superblock gives a size of " +
                    std::to_string(eof) + " bytes in a buffer of " +
                    std::to_string(s.image.allocated),
         false);
  }
  image.size_ = static_cast<size_t>(eof);
  return image;
}

void File::Flush() {
  FileState& s = state();
  for (auto& [path, weak] : s.appendables) {
    if (auto a = weak.lock(); a && a->dataset.valid()) WriteBuffered(*a);
  }
  const std::string root;
  Check(H5Fflush(s.file.get(), H5F_SCOPE_LOCAL), Where{s.path, root},
        "cannot flush file");
}

bool File::is_open() const { return state_ && state_->file.valid(); }

bool File::in_memory() const { return state_ && state_->in_memory; }

const std::string& File::path() const {
  static const std::string kEmpty;
  return state_ ? state_->path : kEmpty;
}

hid_t File::id() const { return state().file.get(); }

internal::FileState& File::state() const {
  Silence();
  if (!state_ || !state_->file.valid()) {
    throw Error("h5: " + (state_ ? state_->path : std::string("(no file)")) +
                ": file is not open");
  }
  return *state_;
}

void File::FlushAppendableAt(const std::string& path) const {
  FileState& s = state();
  auto it = s.appendables.find(path);
  if (it == s.appendables.end()) return;
  if (auto a = it->second.lock(); a && a->dataset.valid()) WriteBuffered(*a);
}

// --- File: structure -----------------------------------------------------

Group File::RequireGroup(const std::string& path) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  const hid_t cached = CachedGroup(s, p, /*create=*/true);
  // The caller's own handle, independent of the cache.
  return Group(Handle(CheckId(H5Oopen(cached, ".", H5P_DEFAULT), where,
                              "cannot open group")),
               p);
}

bool File::Exists(const std::string& path) const {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  // Objects this File holds open exist (Remove() forgets them).
  if (s.groups.count(p)) return true;
  if (auto it = s.appendables.find(p); it != s.appendables.end()) {
    if (auto a = it->second.lock(); a && a->dataset.valid()) return true;
  }
  if (!LinkExists(s.file.get(), p)) return false;
  if (p == "/") return true;
  htri_t exists = H5Oexists_by_name(s.file.get(), p.c_str(), H5P_DEFAULT);
  if (exists < 0) H5Eclear2(H5E_DEFAULT);
  return exists > 0;
}

namespace {

struct LinkRow {
  std::string name;
  H5L_type_t type;
};

herr_t CollectLink(hid_t /*group*/, const char* name, const H5L_info_t* info,
                   void* data) {
  static_cast<std::vector<LinkRow>*>(data)->push_back({name, info->type});
  return 0;
}

}  // namespace

std::vector<Entry> File::List(const std::string& path) const {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  Handle group(CheckId(H5Gopen2(s.file.get(), p.c_str(), H5P_DEFAULT), where,
                       "cannot open group"));
  std::vector<LinkRow> links;
  hsize_t index = 0;
  Check(H5Literate(group.get(), H5_INDEX_NAME, H5_ITER_INC, &index,
                   CollectLink, &links),
        where, "cannot list group");
  std::vector<Entry> out;
  out.reserve(links.size());
  for (const LinkRow& link : links) {
    Entry entry{link.name, Kind::kDangling};
    if (link.type == H5L_TYPE_EXTERNAL) {
      entry.kind = Kind::kExternalLink;
    } else if (link.type == H5L_TYPE_HARD || link.type == H5L_TYPE_SOFT) {
      hid_t obj = H5Oopen(group.get(), link.name.c_str(), H5P_DEFAULT);
      if (obj >= 0) {
        Handle held(obj);
        switch (H5Iget_type(obj)) {
          case H5I_GROUP: entry.kind = Kind::kGroup; break;
          case H5I_DATASET: entry.kind = Kind::kDataset; break;
          case H5I_DATATYPE: entry.kind = Kind::kDatatype; break;
          default: break;
        }
      } else {
        H5Eclear2(H5E_DEFAULT);
      }
    }
    out.push_back(std::move(entry));
  }
  return out;
}

void File::Remove(const std::string& path) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  // Cached groups at or below `p` would outlive their link.
  for (auto it = s.groups.begin(); it != s.groups.end();) {
    const std::string& g = it->first;
    const bool below = p == "/" || g == p ||
                       (g.size() > p.size() && g.compare(0, p.size(), p) == 0 &&
                        g[p.size()] == '/');
    it = below ? s.groups.erase(it) : std::next(it);
  }
  Check(H5Ldelete(s.file.get(), p.c_str(), H5P_DEFAULT), Where{s.path, p},
        "cannot remove link");
  s.appendables.erase(p);
}

void File::CreateSoftLink(const std::string& path,
                          const std::string& target_path) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  if (LinkExists(s.file.get(), p)) Fail(where, "already exists", false);
  Handle lcpl = MakeLcpl(where);
  Check(H5Lcreate_soft(NormalizePath(target_path).c_str(), s.file.get(),
                       p.c_str(), lcpl.get(), H5P_DEFAULT),
        where, "cannot create soft link to " + target_path);
}

void File::CreateExternalLink(const std::string& path,
                              const std::string& target_file,
                              const std::string& target_path) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  if (LinkExists(s.file.get(), p)) Fail(where, "already exists", false);
  Handle lcpl = MakeLcpl(where);
  Check(H5Lcreate_external(target_file.c_str(),
                           NormalizePath(target_path).c_str(), s.file.get(),
                           p.c_str(), lcpl.get(), H5P_DEFAULT),
        where,
        "cannot create external link to " + target_file + ":" + target_path);
}

// --- File: writers -------------------------------------------------------

namespace {

// Creates the dataset at normalized path `p` in its parent group (held open
// by the File; missing levels are made). An existing link is asked about
// only when the creation fails, for the message.
Handle CreateDataset(FileState& s, const std::string& p, hid_t type,
                     hid_t space, hid_t dcpl, hid_t dapl) {
  const Where where{s.path, p};
  if (p == "/") Fail(where, "already exists", false);
  const auto [parent_path, name] = SplitParent(p);
  const hid_t parent = CachedGroup(s, parent_path, /*create=*/true);
  if (dcpl == H5P_DEFAULT) dcpl = PlainCreation(s.plain_dcpl, H5P_DATASET_CREATE, where);
  const hid_t id = H5Dcreate2(parent, name.c_str(), type, space, Lcpl(s, where),
                              dcpl, dapl);
  if (id < 0) {
    const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
    if (exists > 0) {
      H5Eclear2(H5E_DEFAULT);
      Fail(where, "already exists", false);
    }
    Fail(where, "cannot create dataset");
  }
  return Handle(id);
}

// Chunks of whole rows of `dims` (chunk = ChunkDims) filtered into `out`
// (see FilterChunk): no HDF5 call.
void FilterRowChunks(const void* data, const std::vector<hsize_t>& dims,
                     const std::vector<hsize_t>& chunk, const Where& where,
                     std::vector<unsigned char>& bytes, std::vector<size_t>& ends) {
  const size_t row_elements = Product(dims) / dims[0];
  const size_t row_bytes = row_elements * kElementBytes;
  bytes.clear();
  ends.clear();
  for (hsize_t r = 0; r < dims[0]; r += chunk[0]) {
    const size_t nrows = std::min<hsize_t>(chunk[0], dims[0] - r);
    const FilteredChunk c =
        FilterChunk(static_cast<const unsigned char*>(data) + r * row_bytes,
                    nrows * row_elements, chunk[0] * row_elements, where);
    const auto* p = static_cast<const unsigned char*>(c.data);
    bytes.insert(bytes.end(), p, p + c.bytes);
    ends.push_back(bytes.size());
  }
}

// Creates a chunked, compressed dataset and hands it the filtered chunks,
// with its units and description: one batch of HDF5 calls.
void WriteRowChunks(FileState& s, const std::string& p, hid_t file_type,
                    const std::vector<hsize_t>& dims, const std::vector<hsize_t>& chunk,
                    const std::vector<unsigned char>& bytes, const std::vector<size_t>& ends,
                    const std::string& units, const std::string& description) {
  const Where where{s.path, p};
  Batch batch;
  Handle space = SimpleSpace(dims, where);
  Handle dataset = CreateDataset(s, p, file_type, space.get(), CompressedDcpl(s, chunk, where),
                                 H5P_DEFAULT);
  for (size_t k = 0; k < ends.size(); ++k) {
    const size_t begin = k == 0 ? 0 : ends[k - 1];
    WriteChunkBytes(dataset.get(), FilteredChunk{bytes.data() + begin, ends[k] - begin, 0},
                    k * chunk[0], where);
  }
  WriteUnitsAndDescription(s, dataset.get(), units, description, where);
}

void WriteNumeric(FileState& s, const std::string& path, hid_t file_type,
                  hid_t mem_type, const void* data,
                  const std::vector<hsize_t>& dims, const std::string& units,
                  const std::string& description) {
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  const hsize_t n = Product(dims);
  const bool compressed = !dims.empty() && n > 0;
  const std::vector<hsize_t> chunk =
      compressed ? ChunkDims(dims, kElementBytes) : std::vector<hsize_t>();
  // Chunks of whole rows are contiguous in `data`: filter them ourselves,
  // outside HDF5's lock (see FilterChunk), all before the HDF5 calls, which
  // then run as one batch. Other shapes go through H5Dwrite.
  const bool whole_rows =
      compressed && H5Tget_size(file_type) == kElementBytes &&
      std::equal(chunk.begin() + 1, chunk.end(), dims.begin() + 1);
  if (whole_rows) {
    thread_local std::vector<unsigned char> bytes;
    thread_local std::vector<size_t> ends;
    FilterRowChunks(data, dims, chunk, where, bytes, ends);
    WriteRowChunks(s, p, file_type, dims, chunk, bytes, ends, units, description);
    return;
  }
  Batch batch;
  Handle space = SimpleSpace(dims, where);
  const hid_t dcpl = compressed ? CompressedDcpl(s, chunk, where) : H5P_DEFAULT;
  Handle dataset = CreateDataset(s, p, file_type, space.get(), dcpl, H5P_DEFAULT);
  if (n > 0) {
    Check(H5Dwrite(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          where, "cannot write dataset");
  }
  WriteUnitsAndDescription(s, dataset.get(), units, description, where);
}

}  // namespace

AppendableDataset File::CreateAppendable(const std::string& path, size_t width,
                                         const std::string& units,
                                         const std::string& description,
                                         size_t expected_rows) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  if (width == 0) Fail(where, "appendable dataset of width 0", false);
  auto a = std::make_shared<AppendableState>();
  a->file_path = s.path;
  a->path = p;
  a->width = width;
  a->rank = width == 1 ? 1 : 2;
  a->chunk_rows = std::max<size_t>(1, kChunkBytes / (sizeof(double) * width));
  if (expected_rows > 0) {
    const size_t nchunks = (expected_rows + a->chunk_rows - 1) / a->chunk_rows;
    a->chunk_rows = (expected_rows + nchunks - 1) / nchunks;
  }
  // The buffer holds one chunk: sized once, not regrown row by row.
  a->buffer.reserve(a->chunk_rows * width);

  hsize_t dims[2] = {0, width};
  hsize_t max_dims[2] = {H5S_UNLIMITED, width};
  Handle space(CheckId(H5Screate_simple(a->rank, dims, max_dims), where,
                       "H5Screate_simple"));
  std::vector<hsize_t> chunk = {a->chunk_rows};
  if (a->rank == 2) chunk.push_back(width);
  a->dataset = CreateDataset(s, p, H5T_IEEE_F64LE, space.get(),
                             CompressedDcpl(s, chunk, where),
                             NoChunkCacheDapl(s, where));
  WriteUnitsAndDescription(s, a->dataset.get(), units, description, where);
  s.appendables[p] = a;
  return AppendableDataset(std::move(a));
}

void File::WriteArray(const std::string& path, const double* data,
                      const std::vector<hsize_t>& dims,
                      const std::string& units,
                      const std::string& description) {
  WriteNumeric(state(), path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, dims,
               units, description);
}

FilteredArray FilterArray(const double* data, const std::vector<hsize_t>& dims) {
  FilteredArray a;
  const Where where{"(in memory)", "(array)"};
  if (dims.empty() || Product(dims) == 0)
    Fail(where, "FilterArray needs at least one dimension and one element", false);
  a.dims_ = dims;
  a.chunk_ = ChunkDims(dims, kElementBytes);
  if (!std::equal(a.chunk_.begin() + 1, a.chunk_.end(), dims.begin() + 1))
    Fail(where, "FilterArray needs rows of at most 32 KiB", false);
  FilterRowChunks(data, a.dims_, a.chunk_, where, a.bytes_, a.ends_);
  return a;
}

void File::WriteFiltered(const std::string& path, const FilteredArray& array,
                         const std::string& units, const std::string& description) {
  FileState& s = state();
  WriteRowChunks(s, NormalizePath(path), H5T_IEEE_F64LE, array.dims_, array.chunk_, array.bytes_,
                 array.ends_, units, description);
}

void File::WriteArray(const std::string& path, const int64_t* data,
                      const std::vector<hsize_t>& dims,
                      const std::string& units,
                      const std::string& description) {
  WriteNumeric(state(), path, H5T_STD_I64LE, H5T_NATIVE_INT64, data, dims,
               units, description);
}

void File::WriteArray(const std::string& path,
                      const std::vector<std::string>& values,
                      const std::string& description) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  const hid_t type = VlenString(s, where);
  Handle space = SimpleSpace({values.size()}, where);
  Handle dataset = CreateDataset(s, p, type, space.get(), H5P_DEFAULT, H5P_DEFAULT);
  std::vector<const char*> ptrs;
  ptrs.reserve(values.size());
  for (const std::string& v : values) ptrs.push_back(v.c_str());
  if (!values.empty()) {
    Check(H5Dwrite(dataset.get(), type, H5S_ALL, H5S_ALL, StringDxpl(s, where),
                   ptrs.data()),
          where, "cannot write dataset");
  }
  WriteUnitsAndDescription(s, dataset.get(), "", description, where);
}

void File::WriteString(const std::string& path, std::string_view text,
                       const std::string& description) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  const hid_t type = VlenString(s, where);
  Handle dataset = CreateDataset(s, p, type, ScalarSpace(s, where), H5P_DEFAULT,
                                 H5P_DEFAULT);
  const std::string owned(text);
  const char* ptr = owned.c_str();
  Check(H5Dwrite(dataset.get(), type, H5S_ALL, H5S_ALL, StringDxpl(s, where), &ptr),
        where, "cannot write dataset");
  WriteUnitsAndDescription(s, dataset.get(), "", description, where);
}

void File::WriteTable(const std::string& path, const Table& table,
                      const std::string& description) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  if (table.columns.empty()) Fail(where, "table has no columns", false);

  // Field layout, packed in column order.
  std::set<std::string> names;
  std::vector<size_t> offset(table.columns.size());
  std::vector<size_t> size(table.columns.size());
  size_t row_bytes = 0;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const Column& col = table.columns[c];
    const std::string what = "column \"" + col.name + "\"";
    if (col.name.empty()) Fail(where, "column " + std::to_string(c) + " has no name", false);
    if (!names.insert(col.name).second) Fail(where, what + " appears twice", false);
    size_t n = col.type == Column::kFloat64  ? col.f.size()
               : col.type == Column::kInt64 ? col.i.size()
                                            : col.s.size();
    if (n != table.rows) {
      Fail(where, what + " has " + std::to_string(n) + " values, table has " +
                      std::to_string(table.rows) + " rows",
           false);
    }
    size[c] = 8;
    if (col.type == Column::kString) {
      size[c] = 1;
      for (const std::string& v : col.s) size[c] = std::max(size[c], v.size());
    }
    offset[c] = row_bytes;
    row_bytes += size[c];
  }

  Handle file_type(CheckId(H5Tcreate(H5T_COMPOUND, row_bytes), where, "H5Tcreate"));
  Handle mem_type(CheckId(H5Tcreate(H5T_COMPOUND, row_bytes), where, "H5Tcreate"));
  std::vector<char> rows(std::max<size_t>(1, table.rows * row_bytes), '\0');
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const Column& col = table.columns[c];
    const char* name = col.name.c_str();
    const std::string what = "cannot add column \"" + col.name + "\"";
    switch (col.type) {
      case Column::kFloat64:
        Check(H5Tinsert(file_type.get(), name, offset[c], H5T_IEEE_F64LE), where, what);
        Check(H5Tinsert(mem_type.get(), name, offset[c], H5T_NATIVE_DOUBLE), where, what);
        for (size_t r = 0; r < table.rows; ++r) {
          std::memcpy(&rows[r * row_bytes + offset[c]], &col.f[r], 8);
        }
        break;
      case Column::kInt64:
        Check(H5Tinsert(file_type.get(), name, offset[c], H5T_STD_I64LE), where, what);
        Check(H5Tinsert(mem_type.get(), name, offset[c], H5T_NATIVE_INT64), where, what);
        for (size_t r = 0; r < table.rows; ++r) {
          std::memcpy(&rows[r * row_bytes + offset[c]], &col.i[r], 8);
        }
        break;
      case Column::kString: {
        Handle str = FixedStringType(size[c], where);
        Check(H5Tinsert(file_type.get(), name, offset[c], str.get()), where, what);
        Check(H5Tinsert(mem_type.get(), name, offset[c], str.get()), where, what);
        for (size_t r = 0; r < table.rows; ++r) {
          std::memcpy(&rows[r * row_bytes + offset[c]], col.s[r].data(),
                      col.s[r].size());
        }
        break;
      }
    }
  }

  const std::vector<hsize_t> dims = {table.rows};
  Handle space = SimpleSpace(dims, where);
  const hid_t dcpl = table.rows > 0
                         ? CompressedDcpl(s, ChunkDims(dims, row_bytes), where)
                         : H5P_DEFAULT;
  Handle dataset =
      CreateDataset(s, p, file_type.get(), space.get(), dcpl, H5P_DEFAULT);
  if (table.rows > 0) {
    Check(H5Dwrite(dataset.get(), mem_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                   rows.data()),
          where, "cannot write table");
  }
  std::vector<std::string> units;
  for (const Column& col : table.columns) units.push_back(col.units);
  WriteStringAttrs(s, dataset.get(), "units", units, false, false, where);
  if (!description.empty()) {
    WriteStringAttr(s, dataset.get(), "description", description, false, where);
  }
}

// --- File: attributes ----------------------------------------------------

void File::SetAttr(const std::string& path, const std::string& name,
                   double value) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  AttrTarget obj(s, p);
  WriteAttrRaw(s, obj.id(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value,
               true, where);
}

void File::SetAttr(const std::string& path, const std::string& name,
                   int64_t value) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  AttrTarget obj(s, p);
  WriteAttrRaw(s, obj.id(), name, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &value,
               true, where);
}

void File::SetAttr(const std::string& path, const std::string& name,
                   std::string_view value) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  AttrTarget obj(s, p);
  WriteStringAttr(s, obj.id(), name, value, true, where);
}

void File::SetAttr(const std::string& path, const std::string& name,
                   const std::vector<double>& value) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  AttrTarget obj(s, p);
  WriteAttrRaw(s, obj.id(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
               {value.size()}, value.data(), true, where);
}

void File::SetAttr(const std::string& path, const std::string& name,
                   const std::vector<int64_t>& value) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  AttrTarget obj(s, p);
  WriteAttrRaw(s, obj.id(), name, H5T_STD_I64LE, H5T_NATIVE_INT64,
               {value.size()}, value.data(), true, where);
}

void File::SetAttr(const std::string& path, const std::string& name,
                   const std::vector<std::string>& value) {
  FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  AttrTarget obj(s, p);
  WriteStringAttrs(s, obj.id(), name, value, false, true, where);
}

// --- File: readers -------------------------------------------------------

namespace {

template <typename T>
void ReadNumeric(const FileState& s, const std::string& p, hid_t mem_type,
                 std::vector<T>& out, std::vector<hsize_t>& dims) {
  const Where where{s.path, p};
  Handle dataset = OpenDataset(s.file.get(), where);
  Handle type(CheckId(H5Dget_type(dataset.get()), where, "H5Dget_type"));
  if (!IsNumeric(type.get())) Fail(where, "dataset is not numeric", false);
  Handle space(CheckId(H5Dget_space(dataset.get()), where, "H5Dget_space"));
  dims = SpaceDims(space.get(), where);
  out.resize(SpaceCount(space.get(), where));
  if (!out.empty()) {
    Check(H5Dread(dataset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                  out.data()),
          where, "cannot read dataset");
  }
}

// Reads a numeric attribute of any shape.
template <typename T>
std::vector<T> ReadNumericAttr(const FileState& s, const std::string& p,
                               const std::string& name, hid_t mem_type) {
  const Where where{s.path, p};
  const std::string what = "attribute \"" + name + "\"";
  Handle attr(CheckId(H5Aopen_by_name(s.file.get(), p.c_str(), name.c_str(),
                                      H5P_DEFAULT, H5P_DEFAULT),
                      where, "cannot open " + what));
  Handle type(CheckId(H5Aget_type(attr.get()), where, "H5Aget_type"));
  if (!IsNumeric(type.get())) Fail(where, what + " is not numeric", false);
  Handle space(CheckId(H5Aget_space(attr.get()), where, "H5Aget_space"));
  std::vector<T> out(SpaceCount(space.get(), where));
  if (!out.empty()) {
    Check(H5Aread(attr.get(), mem_type, out.data()), where, "cannot read " + what);
  }
  return out;
}

template <typename T>
T OneValue(const std::vector<T>& values, const Where& where,
           const std::string& name) {
  if (values.size() != 1) {
    Fail(where,
         "attribute \"" + name + "\" holds " + std::to_string(values.size()) +
             " values, expected one",
         false);
  }
  return values.front();
}

}  // namespace

void File::ReadDoubles(const std::string& path, std::vector<double>& out,
                       std::vector<hsize_t>& dims) const {
  const std::string p = NormalizePath(path);
  FlushAppendableAt(p);
  ReadNumeric(state(), p, H5T_NATIVE_DOUBLE, out, dims);
}

std::vector<double> File::ReadDoubles(const std::string& path) const {
  std::vector<double> out;
  std::vector<hsize_t> dims;
  ReadDoubles(path, out, dims);
  return out;
}

void File::ReadInt64s(const std::string& path, std::vector<int64_t>& out,
                      std::vector<hsize_t>& dims) const {
  const std::string p = NormalizePath(path);
  ReadNumeric(state(), p, H5T_NATIVE_INT64, out, dims);
}

std::vector<std::string> File::ReadStrings(const std::string& path) const {
  const FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  Handle dataset = OpenDataset(s.file.get(), where);
  Handle type(CheckId(H5Dget_type(dataset.get()), where, "H5Dget_type"));
  Handle space(CheckId(H5Dget_space(dataset.get()), where, "H5Dget_space"));
  const size_t n = SpaceCount(space.get(), where);
  return ReadStringElements(
      type.get(), space.get(), n, where, "dataset", [&](hid_t mem, void* buf) {
        return H5Dread(dataset.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
      });
}

std::string File::ReadString(const std::string& path) const {
  std::vector<std::string> values = ReadStrings(path);
  if (values.size() != 1) {
    const std::string p = NormalizePath(path);
    Fail(Where{state().path, p},
         "holds " + std::to_string(values.size()) + " strings, expected one",
         false);
  }
  return values.front();
}

std::vector<hsize_t> File::Dims(const std::string& path) const {
  const std::string p = NormalizePath(path);
  FlushAppendableAt(p);
  const FileState& s = state();
  const Where where{s.path, p};
  Handle dataset = OpenDataset(s.file.get(), where);
  Handle space(CheckId(H5Dget_space(dataset.get()), where, "H5Dget_space"));
  return SpaceDims(space.get(), where);
}

Table File::ReadTable(const std::string& path) const {
  const FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  Handle dataset = OpenDataset(s.file.get(), where);
  Handle file_type(CheckId(H5Dget_type(dataset.get()), where, "H5Dget_type"));
  if (H5Tget_class(file_type.get()) != H5T_COMPOUND) {
    Fail(where, "dataset is not a compound table", false);
  }
  Handle space(CheckId(H5Dget_space(dataset.get()), where, "H5Dget_space"));
  if (SpaceDims(space.get(), where).size() != 1) {
    Fail(where, "table dataset is not one-dimensional", false);
  }
  Table table;
  table.rows = SpaceCount(space.get(), where);

  // A native memory layout with the file's member names.
  const int nmembers = H5Tget_nmembers(file_type.get());
  if (nmembers < 0) Fail(where, "cannot read table type");
  struct Field {
    Handle type;
    size_t offset;
    bool variable;
  };
  std::vector<Field> fields;
  size_t row_bytes = 0;
  for (int m = 0; m < nmembers; ++m) {
    char* raw_name = H5Tget_member_name(file_type.get(), m);
    if (raw_name == nullptr) Fail(where, "cannot read table member name");
    Column col;
    col.name = raw_name;
    H5free_memory(raw_name);
    Handle member(CheckId(H5Tget_member_type(file_type.get(), m), where,
                          "H5Tget_member_type"));
    Field field{Handle(), 0, false};
    size_t bytes = 8;
    switch (H5Tget_class(member.get())) {
      case H5T_FLOAT:
        col.type = Column::kFloat64;
        field.type.reset(CheckId(H5Tcopy(H5T_NATIVE_DOUBLE), where, "H5Tcopy"));
        break;
      case H5T_INTEGER:
        col.type = Column::kInt64;
        field.type.reset(CheckId(H5Tcopy(H5T_NATIVE_INT64), where, "H5Tcopy"));
        break;
      case H5T_STRING:
        col.type = Column::kString;
        field.type.reset(CheckId(H5Tcopy(member.get()), where, "H5Tcopy"));
        field.variable = H5Tis_variable_str(member.get()) > 0;
        bytes = field.variable ? sizeof(char*) : H5Tget_size(member.get());
        break;
      default:
        Fail(where,
             "table column \"" + col.name +
                 "\" is neither float, integer nor string",
             false);
    }
    // Keep 8-byte values aligned; fixed strings pack.
    if (col.type != Column::kString || field.variable) {
      row_bytes = (row_bytes + 7) / 8 * 8;
    }
    field.offset = row_bytes;
    row_bytes += bytes;
    fields.push_back(std::move(field));
    table.columns.push_back(std::move(col));
  }
  row_bytes = std::max<size_t>(1, (row_bytes + 7) / 8 * 8);
  Handle mem_type(CheckId(H5Tcreate(H5T_COMPOUND, row_bytes), where, "H5Tcreate"));
  for (size_t c = 0; c < fields.size(); ++c) {
    Check(H5Tinsert(mem_type.get(), table.columns[c].name.c_str(),
                    fields[c].offset, fields[c].type.get()),
          where, "cannot build table type");
  }

  std::vector<char> rows(std::max<size_t>(1, table.rows * row_bytes));
  if (table.rows > 0) {
    Check(H5Dread(dataset.get(), mem_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                  rows.data()),
          where, "cannot read table");
  }
  bool any_variable = false;
  for (size_t c = 0; c < fields.size(); ++c) {
    Column& col = table.columns[c];
    const size_t off = fields[c].offset;
    for (size_t r = 0; r < table.rows; ++r) {
      const char* cell = &rows[r * row_bytes + off];
      switch (col.type) {
        case Column::kFloat64: {
          double v;
          std::memcpy(&v, cell, 8);
          col.f.push_back(v);
          break;
        }
        case Column::kInt64: {
          int64_t v;
          std::memcpy(&v, cell, 8);
          col.i.push_back(v);
          break;
        }
        case Column::kString:
          if (fields[c].variable) {
            char* v;
            std::memcpy(&v, cell, sizeof(v));
            col.s.emplace_back(v ? v : "");
            any_variable = true;
          } else {
            col.s.push_back(FromFixed(cell, H5Tget_size(fields[c].type.get())));
          }
          break;
      }
    }
  }
  if (any_variable) ReclaimVlen(mem_type.get(), space.get(), rows.data());

  if (H5Aexists(dataset.get(), "units") > 0) {
    std::vector<std::string> units = ReadAttrStrings(p, "units");
    if (units.size() == table.columns.size()) {
      for (size_t c = 0; c < units.size(); ++c) table.columns[c].units = units[c];
    }
  }
  H5Eclear2(H5E_DEFAULT);
  return table;
}

bool File::HasAttr(const std::string& path, const std::string& name) const {
  const FileState& s = state();
  const std::string p = NormalizePath(path);
  htri_t exists = H5Aexists_by_name(s.file.get(), p.c_str(), name.c_str(),
                                    H5P_DEFAULT);
  Check(exists, Where{s.path, p}, "cannot query attribute \"" + name + "\"");
  return exists > 0;
}

namespace {

herr_t CollectAttrName(hid_t /*obj*/, const char* name,
                       const H5A_info_t* /*info*/, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

std::vector<std::string> File::ListAttrs(const std::string& path) const {
  const FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  Handle obj = OpenObject(s.file.get(), where);
  std::vector<std::string> names;
  hsize_t index = 0;
  Check(H5Aiterate2(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &index,
                    CollectAttrName, &names),
        where, "cannot list attributes");
  return names;
}

double File::ReadAttrDouble(const std::string& path,
                            const std::string& name) const {
  const std::string p = NormalizePath(path);
  const FileState& s = state();
  return OneValue(ReadNumericAttr<double>(s, p, name, H5T_NATIVE_DOUBLE),
                  Where{s.path, p}, name);
}

int64_t File::ReadAttrInt(const std::string& path,
                          const std::string& name) const {
  const std::string p = NormalizePath(path);
  const FileState& s = state();
  return OneValue(ReadNumericAttr<int64_t>(s, p, name, H5T_NATIVE_INT64),
                  Where{s.path, p}, name);
}

std::vector<double> File::ReadAttrDoubles(const std::string& path,
                                          const std::string& name) const {
  return ReadNumericAttr<double>(state(), NormalizePath(path), name,
                                 H5T_NATIVE_DOUBLE);
}

std::vector<int64_t> File::ReadAttrInts(const std::string& path,
                                        const std::string& name) const {
  return ReadNumericAttr<int64_t>(state(), NormalizePath(path), name,
                                  H5T_NATIVE_INT64);
}

std::vector<std::string> File::ReadAttrStrings(const std::string& path,
                                               const std::string& name) const {
  const FileState& s = state();
  const std::string p = NormalizePath(path);
  const Where where{s.path, p};
  const std::string what = "attribute \"" + name + "\"";
  Handle attr(CheckId(H5Aopen_by_name(s.file.get(), p.c_str(), name.c_str(),
                                      H5P_DEFAULT, H5P_DEFAULT),
                      where, "cannot open " + what));
  Handle type(CheckId(H5Aget_type(attr.get()), where, "H5Aget_type"));
  Handle space(CheckId(H5Aget_space(attr.get()), where, "H5Aget_space"));
  const size_t n = SpaceCount(space.get(), where);
  return ReadStringElements(type.get(), space.get(), n, where, what,
                            [&](hid_t mem, void* buf) {
                              return H5Aread(attr.get(), mem, buf);
                            });
}

std::string File::ReadAttrString(const std::string& path,
                                 const std::string& name) const {
  const std::string p = NormalizePath(path);
  return OneValue(ReadAttrStrings(p, name), Where{state().path, p}, name);
}

}  // namespace openkrash::h5
