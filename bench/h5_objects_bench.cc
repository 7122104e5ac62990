// What HDF5 itself costs per case file, before any data (issue 6): a file
// built in memory (core driver, as every case is) with N chunked,
// shuffle+deflate datasets of 1001 x 3 doubles, each handed one already
// filtered chunk (H5Dwrite_chunk) and given a "units" and a "description"
// string attribute, in groups of six, then closed. This is the work a case
// does under HDF5's global lock, so it bounds how far writing can shrink
// with the SPEC §5 layout. A section-drop case has 231 datasets, 52 groups
// and 595 attributes.
//
//   raw/N       the HDF5 C API alone (no openkrash code)
//   openkrash/N the same objects through h5::File (WriteFiltered, SetAttr,
//               CloseToImage), i.e. what the run writer pays
//
// Counter: per_dataset = time per file / N.
#include <benchmark/benchmark.h>

#include <hdf5.h>

#include <string>
#include <vector>

#include "scheduler/h5file.h"

namespace {

constexpr hsize_t kRows = 1001, kWidth = 3;

void BM_Raw(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool attrs = state.range(1) != 0;
  std::vector<unsigned char> chunk(4000, 0x5a);  // stands in for a filtered chunk
  for (auto _ : state) {
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(fapl, 1 << 20, 0);
    hid_t f = H5Fcreate("h5_objects_bench.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    const hsize_t cdims[2] = {kRows, kWidth};
    H5Pset_chunk(dcpl, 2, cdims);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, 1);
    H5Pset_obj_track_times(dcpl, 0);
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, H5T_VARIABLE);
    H5Tset_cset(str, H5T_CSET_UTF8);
    hid_t scalar = H5Screate(H5S_SCALAR);
    const hsize_t dims[2] = {kRows, kWidth};
    hid_t space = H5Screate_simple(2, dims, nullptr);
    for (int d = 0; d < n; ++d) {
      const std::string name = "/masses/m" + std::to_string(d / 6) + "/d" + std::to_string(d % 6);
      hid_t ds = H5Dcreate2(f, name.c_str(), H5T_IEEE_F64LE, space, lcpl, dcpl, H5P_DEFAULT);
      const hsize_t offset[2] = {0, 0};
      H5Dwrite_chunk(ds, H5P_DEFAULT, 0, offset, chunk.size(), chunk.data());
      if (attrs) {
        for (const char* a : {"units", "description"}) {
          hid_t at = H5Acreate2(ds, a, str, scalar, H5P_DEFAULT, H5P_DEFAULT);
          const char* v = "m/s^2: accelerometer reading, body axes";
          H5Awrite(at, str, &v);
          H5Aclose(at);
        }
      }
      H5Dclose(ds);
    }
    H5Sclose(space);
    H5Sclose(scalar);
    H5Tclose(str);
    H5Pclose(lcpl);
    H5Pclose(dcpl);
    H5Fclose(f);
    H5Pclose(fapl);
  }
  state.counters["per_dataset"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Openkrash(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<double> data(kRows * kWidth);
  for (size_t k = 0; k < data.size(); ++k) data[k] = 1.0 + 1e-3 * static_cast<double>(k);
  const openkrash::h5::FilteredArray series = openkrash::h5::FilterArray(data.data(), {kRows, kWidth});
  for (auto _ : state) {
    openkrash::h5::Batch batch;
    openkrash::h5::File f = openkrash::h5::File::CreateInMemory("h5_objects_bench.h5", 1 << 20);
    for (int d = 0; d < n; ++d) {
      const std::string name = "/masses/m" + std::to_string(d / 6) + "/d" + std::to_string(d % 6);
      f.WriteFiltered(name, series, "m/s^2", "accelerometer reading, body axes");
    }
    const openkrash::h5::FileImage image = f.CloseToImage();
    benchmark::DoNotOptimize(image.data());
  }
  state.counters["per_dataset"] = benchmark::Counter(
      n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_Raw)->ArgNames({"datasets", "attrs"})->Args({231, 1})->Args({231, 0})->Args({33, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Openkrash)->ArgName("datasets")->Arg(231)->Arg(33)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
