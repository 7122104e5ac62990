// A small RAII layer over the HDF5 C API: the only place in OpenKRASH that
// calls HDF5 (SPEC §5).
//
// Design notes
// ------------
// * Errors. HDF5's automatic error-stack printing is switched off (per
//   thread: Debian's libhdf5 is built thread-safe, where the setting is
//   thread-local) and every failure becomes an `Error` whose message names the
//   file and the object path, followed by HDF5's own description, e.g.
//     h5: cases/c12.h5:/masses/floor/position: cannot create dataset: ...
// * Paths are absolute within the file ("masses/floor" and "/masses/floor"
//   are the same object). Writers create missing parent groups on demand.
// * Format. Files are written with library-version bounds [v18, v18]: link
//   and attribute messages that scale to thousands of children, and nothing
//   newer than HDF5 1.8 can read (v1 B-tree chunk index), so h5py of Debian 12
//   (HDF5 1.10), HDFView 2.x/3.x and old tools all read them.
// * Numbers are stored as IEEE little-endian float64 / int64.
// * Strings. Attributes and string datasets use variable-length UTF-8 strings
//   (h5py returns `str` for attributes; for datasets use `.asstr()`).
//   Compound tables store strings as fixed-length, null-padded UTF-8 of the
//   longest value's byte length: h5py returns a plain structured numpy array
//   (`S<n>` fields, no object dtype) that `pandas.DataFrame(f["cases"][:])`
//   takes directly; decode with `.str.decode("utf-8")`. A consequence: values
//   cannot carry trailing NUL bytes.
// * Series. `AppendableDataset` grows along axis 0 and buffers one chunk of
//   rows in memory; each full chunk is written once (a Flush() writes the
//   partial chunk, which is written again when complete). Chunks are ~32 KiB,
//   deflate level 4 after shuffle. Width 1 gives a 1-D dataset [n]; width w>1
//   gives [n, w].
// * Whole arrays written by `WriteArray`/`WriteTable` are chunked and
//   compressed the same way (empty and scalar datasets are contiguous: there
//   is nothing to compress).
// * Compression outside HDF5's lock. Shuffle and deflate of series and of
//   numeric whole arrays (chunks of whole rows) run in this layer, byte for
//   byte as HDF5's own filters, and the filtered chunks go to the file with
//   H5Dwrite_chunk; the datasets still declare shuffle + deflate, so readers
//   decode them as usual. (Thread-safe libhdf5 runs every call, filters
//   included, under one global lock.) Tables and other chunk shapes are
//   filtered by HDF5 in H5Dwrite.
// * Every dataset written here carries a "units" attribute (empty string
//   when dimensionless) and, when given, a "description" attribute.
// * Files in memory. Thread-safe libhdf5 also holds its lock through every
//   metadata write and the system calls under it, so a run file is built by
//   `CreateInMemory` with HDF5's core driver (no backing store) and
//   `CloseToImage` hands back its bytes; the caller writes them to disk
//   (AtomicOutput::CommitBytes) outside the lock. The image is the same
//   HDF5 file a disk-backed File would hold: same objects, layout and bytes
//   of data.
// * Fewer calls per object. A File keeps the groups its writers touched open
//   (a dataset is created in its parent by name, an attribute on a group
//   needs no open) and reuses one set of creation properties; attributes of
//   a dataset just created are not looked up before they are made.
// * Batches. Thread-safe libhdf5 takes its lock around each call, so two
//   threads that each make hundreds of short calls in a row (creating a
//   run's datasets, closing them) hand the lock back and forth on every call,
//   a futex wake and a context switch each time. A `Batch` held around such
//   a run of calls makes other threads' batches wait once instead. Filtering
//   stays outside batches: AppendableDataset::Filter() compresses a series'
//   last chunk before the batch that closes it, and WriteArray filters all
//   its chunks before its calls.
// * Thread use: one File object per thread; HDF5 serialises calls internally.
#ifndef OPENKRASH_SCHEDULER_H5FILE_H_
#define OPENKRASH_SCHEDULER_H5FILE_H_

#include <hdf5.h>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace openkrash::h5 {

// Every failure of this layer; the message names file and object path.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// While alive, no other thread's Batch runs: wrap a long run of HDF5 calls
// (no computation) in one. Nests within a thread.
class Batch {
 public:
  Batch();
  ~Batch();
  Batch(const Batch&) = delete;
  Batch& operator=(const Batch&) = delete;
};

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& other) noexcept : id_(other.release()) {}
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  hid_t release() {
    hid_t id = id_;
    id_ = -1;
    return id;
  }
  void reset(hid_t id = -1);

 private:
  hid_t id_ = -1;
};

// An open group; writes go through File with full paths, so this is mostly a
// proof the group exists and a handle for callers that want one.
class Group {
 public:
  Group(Handle handle, std::string path)
      : handle_(std::move(handle)), path_(std::move(path)) {}
  hid_t id() const { return handle_.get(); }
  const std::string& path() const { return path_; }

 private:
  Handle handle_;
  std::string path_;
};

namespace internal {
struct AppendableState;
struct FileState;
}  // namespace internal

// A double dataset growing along axis 0: [n] for width 1, [n, width]
// otherwise. Rows are buffered and written one chunk at a time; Flush() and
// Close() write the remainder. The destructor flushes too but cannot report
// errors, so call Close() where losing data matters. File::Close() flushes and
// closes every appendable dataset still open on that file.
class AppendableDataset {
 public:
  AppendableDataset() = default;
  AppendableDataset(AppendableDataset&&) noexcept = default;
  AppendableDataset& operator=(AppendableDataset&& other) noexcept;
  AppendableDataset(const AppendableDataset&) = delete;
  AppendableDataset& operator=(const AppendableDataset&) = delete;
  ~AppendableDataset();

  // Appends `nrows` rows of `width()` doubles each, row-major.
  void Append(const double* rows, size_t nrows);
  // Appends one row of `width()` values.
  void Append(const std::vector<double>& row);
  // Appends one value; only for width 1.
  void Append(double value);
  // Writes buffered rows to the file (does not fsync).
  void Flush();
  // Shuffles and deflates the buffered rows now, without any HDF5 call, so
  // that the next Flush() or Close() only hands the chunk to HDF5 (e.g.
  // inside a Batch). Appending afterwards makes it stale, not wrong.
  void Filter();
  // Flushes and releases the dataset; further appends throw.
  void Close();

  bool is_open() const;
  size_t width() const;
  // Rows appended so far, buffered or written.
  size_t rows() const;
  // Rows per chunk, which is also the buffer size.
  size_t chunk_rows() const;
  const std::string& path() const;

 private:
  friend class File;
  explicit AppendableDataset(std::shared_ptr<internal::AppendableState> state)
      : state_(std::move(state)) {}
  std::shared_ptr<internal::AppendableState> state_;
};

// A column of a compound table; only the vector matching `type` is used and
// it must hold exactly Table::rows values.
struct Column {
  enum Type { kFloat64, kInt64, kString };
  std::string name;
  Type type = kFloat64;
  std::vector<double> f;
  std::vector<int64_t> i;
  std::vector<std::string> s;
  std::string units;
};

// A 1-D compound dataset: one field per column, in order. Units are stored as
// the attribute "units", an array of strings aligned with the columns.
struct Table {
  std::vector<Column> columns;
  size_t rows = 0;

  // Index of the column named `name`, or -1.
  int Find(std::string_view name) const;
};

// A numeric array of 8-byte elements (doubles) already chunked, shuffled
// and deflated exactly as File::WriteArray stores it, made by FilterArray
// without any HDF5 call, hence outside HDF5's lock, and written by
// File::WriteFiltered in a few HDF5 calls: threads writing their own files
// then compress at the same time and take turns only for the metadata.
class FilteredArray {
 public:
  const std::vector<hsize_t>& dims() const { return dims_; }

 private:
  friend FilteredArray FilterArray(const double* data, const std::vector<hsize_t>& dims);
  friend class File;
  std::vector<hsize_t> dims_;
  std::vector<hsize_t> chunk_;           // chunk shape (whole rows)
  std::vector<unsigned char> bytes_;     // the filtered chunks, one after another
  std::vector<size_t> ends_;             // end offset of each chunk in bytes_
};

// `dims` non-empty, every dimension > 0; reads the product of dims doubles.
FilteredArray FilterArray(const double* data, const std::vector<hsize_t>& dims);

// The bytes of a complete HDF5 file built in memory (File::CloseToImage).
class FileImage {
 public:
  const char* data() const { return bytes_.get(); }
  size_t size() const { return size_; }

 private:
  friend class File;
  struct Free {
    void operator()(char* p) const { std::free(p); }
  };
  std::unique_ptr<char, Free> bytes_;
  size_t size_ = 0;
};

enum class Kind { kGroup, kDataset, kDatatype, kExternalLink, kDangling };

struct Entry {
  std::string name;  // Link name within the listed group.
  Kind kind;
};

class File {
 public:
  // Creates (truncating) a file for writing.
  static File Create(const std::string& path);
  // Creates a file held in memory only; nothing is written to disk.
  // `name` names it in messages and must not be the name of another open
  // file. `size_hint`: the expected file size in bytes (0 = unknown), so the
  // image is allocated once. Close() discards it; CloseToImage() keeps it.
  static File CreateInMemory(const std::string& name, size_t size_hint = 0);
  static File OpenReadOnly(const std::string& path);
  // Opens an existing file for reading and writing (e.g. results.h5 reruns).
  static File OpenReadWrite(const std::string& path);

  File() = default;
  File(File&&) noexcept;
  File& operator=(File&&) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  // Closes like Close() but swallows errors.
  ~File();

  // Flushes and closes every open AppendableDataset, then the file. Objects
  // still open elsewhere (Group handles) keep the file open until released.
  void Close();
  // For a file made by CreateInMemory: closes it like Close() and returns
  // the bytes of the complete HDF5 file, exactly those a disk-backed File
  // would have left, ready to be written out. (Closing an in-memory file
  // also closes objects still open in it: Group handles become invalid.)
  FileImage CloseToImage();
  // Writes buffered appendable rows and asks HDF5 to flush its caches.
  void Flush();

  bool is_open() const;
  // Made by CreateInMemory.
  bool in_memory() const;
  const std::string& path() const;
  hid_t id() const;

  // --- Structure ---------------------------------------------------------
  // Opens the group at `path`, creating it and its parents when missing.
  Group RequireGroup(const std::string& path);
  // True if `path` names an object (links resolved; a dangling soft or
  // external link is false). "/" always exists.
  bool Exists(const std::string& path) const;
  // Children of the group at `path`, sorted by name. External links are
  // reported as kExternalLink without opening the target file.
  std::vector<Entry> List(const std::string& path) const;
  // Removes the link at `path` (the space is not reclaimed).
  void Remove(const std::string& path);
  void CreateSoftLink(const std::string& path, const std::string& target_path);
  // `target_file` is stored as given; a relative name is resolved by HDF5
  // against the directory of this file first, then the working directory.
  void CreateExternalLink(const std::string& path,
                          const std::string& target_file,
                          const std::string& target_path);

  // --- Writers -----------------------------------------------------------
  // `width` >= 1; see AppendableDataset. `expected_rows` (0 = unknown)
  // spreads that many rows evenly over the fewest chunks of at most the
  // default size: a series then compresses little padding (1001 rows of 6
  // make two chunks of 501 rows, not two of 682 of which 363 are zeros).
  AppendableDataset CreateAppendable(const std::string& path, size_t width,
                                     const std::string& units,
                                     const std::string& description,
                                     size_t expected_rows = 0);
  // `dims` empty writes a scalar; the product of dims elements are read.
  void WriteArray(const std::string& path, const double* data,
                  const std::vector<hsize_t>& dims, const std::string& units,
                  const std::string& description);
  void WriteArray(const std::string& path, const int64_t* data,
                  const std::vector<hsize_t>& dims, const std::string& units,
                  const std::string& description);
  // The array FilterArray made, as WriteArray(path, data, dims, ...) would
  // have written it.
  void WriteFiltered(const std::string& path, const FilteredArray& array,
                     const std::string& units, const std::string& description);
  // 1-D variable-length UTF-8 string dataset.
  void WriteArray(const std::string& path,
                  const std::vector<std::string>& values,
                  const std::string& description);
  void WriteArray(const std::string& path, const std::vector<double>& values,
                  const std::string& units, const std::string& description) {
    WriteArray(path, values.data(), {values.size()}, units, description);
  }
  // Scalar variable-length UTF-8 string dataset, for long text such as the
  // model JSON (provenance).
  void WriteString(const std::string& path, std::string_view text,
                   const std::string& description);
  void WriteTable(const std::string& path, const Table& table,
                  const std::string& description = "");

  // --- Attributes on any object (group or dataset; "/" is the root) -------
  // An existing attribute of the same name is replaced.
  void SetAttr(const std::string& path, const std::string& name, double value);
  void SetAttr(const std::string& path, const std::string& name,
               int64_t value);
  template <std::integral T>
  void SetAttr(const std::string& path, const std::string& name, T value) {
    SetAttr(path, name, static_cast<int64_t>(value));
  }
  void SetAttr(const std::string& path, const std::string& name,
               std::string_view value);
  void SetAttr(const std::string& path, const std::string& name,
               const char* value) {
    SetAttr(path, name, std::string_view(value));
  }
  void SetAttr(const std::string& path, const std::string& name,
               const std::string& value) {
    SetAttr(path, name, std::string_view(value));
  }
  void SetAttr(const std::string& path, const std::string& name,
               const std::vector<double>& value);
  void SetAttr(const std::string& path, const std::string& name,
               const std::vector<int64_t>& value);
  void SetAttr(const std::string& path, const std::string& name,
               const std::vector<std::string>& value);

  // --- Readers -----------------------------------------------------------
  // Any numeric dataset, converted to double; `dims` gets its shape ({} for
  // a scalar). Rows still buffered in an AppendableDataset of this File at
  // `path` are flushed first.
  void ReadDoubles(const std::string& path, std::vector<double>& out,
                   std::vector<hsize_t>& dims) const;
  std::vector<double> ReadDoubles(const std::string& path) const;
  void ReadInt64s(const std::string& path, std::vector<int64_t>& out,
                  std::vector<hsize_t>& dims) const;
  // A string dataset (variable- or fixed-length), flattened.
  std::vector<std::string> ReadStrings(const std::string& path) const;
  // A scalar string dataset (WriteString).
  std::string ReadString(const std::string& path) const;
  Table ReadTable(const std::string& path) const;
  // Shape of a dataset.
  std::vector<hsize_t> Dims(const std::string& path) const;

  bool HasAttr(const std::string& path, const std::string& name) const;
  // Attribute names of an object, sorted.
  std::vector<std::string> ListAttrs(const std::string& path) const;
  double ReadAttrDouble(const std::string& path, const std::string& name) const;
  int64_t ReadAttrInt(const std::string& path, const std::string& name) const;
  std::string ReadAttrString(const std::string& path,
                             const std::string& name) const;
  std::vector<double> ReadAttrDoubles(const std::string& path,
                                      const std::string& name) const;
  std::vector<int64_t> ReadAttrInts(const std::string& path,
                                    const std::string& name) const;
  std::vector<std::string> ReadAttrStrings(const std::string& path,
                                           const std::string& name) const;

 private:
  explicit File(std::shared_ptr<internal::FileState> state)
      : state_(std::move(state)) {}
  internal::FileState& state() const;
  void FlushAppendableAt(const std::string& path) const;
  std::shared_ptr<internal::FileState> state_;
};

// "masses/floor/" -> "/masses/floor"; "" -> "/".
std::string NormalizePath(std::string_view path);

}  // namespace openkrash::h5

#endif  // OPENKRASH_SCHEDULER_H5FILE_H_
