// File → terrain map: points per second of slipnav's pipeline (read, levelling, voxels, normals,
// growing, refits, boundaries, edges, OctoMap written) against a plain PCL chain (read, VoxelGrid
// 5 cm → NormalEstimationOMP → RegionGrowing) on the same files, in the same run. The clouds are
// a generated terrain field (MakeTerrainField) sampled by the LiDAR simulator at 100 k, 1 M and 4 M points,
// and the real recorded clouds of ../shared/realdata (or $SLIPNAV_REALDATA) where that folder is
// found: two single LiDAR scans (OS1-128, HDL-32) and two dense clouds of the DRC terrain.
//
//   cmake --workflow --preset bench && ./build/bench/perception/perception_bench
//
// On the real clouds, one-shot is `slipnav segment FILE --up auto` (read, the up direction found,
// segmented, the OctoMap written); the stream is a Segmenter fed the same scan again with the up
// direction of the first call kept, as a mapping loop keeps it between consecutive scans (the data
// has single scans only).
//
// It lives in perception/ because the reference chain is PCL.
//
// Every iteration starts from memory the kernel has to provide, as a fresh process does (the CLI's
// case): the allocator's free memory is handed back (malloc_trim) before each one, outside the
// timing. Without it, glibc serves blocks under 32 MiB from memory freed by the previous iteration
// and larger ones fresh from the kernel (mmap, pages zeroed on first touch), so 1 M points —
// whose arrays stay under 32 MiB — would look cheaper per point than 4 M: a property of the
// allocator's thresholds, not of the pipeline.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <pcl/filters/filter.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>

#include "slipnav/maps/io/occupancy.h"
#include "slipnav/maps/sim/lidar_sim.h"
#include "slipnav/perception/pipeline.h"

namespace {

namespace fs = std::filesystem;

// Hands the allocator's free memory back to the kernel, outside the timing.
void StartCold(benchmark::State& state) {
  state.PauseTiming();
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
  state.ResumeTiming();
}

// Writes (once) the two-ramp scene with about `points` returns, and returns the file.
std::string SceneFile(long points) {
  static std::map<long, std::string> files;
  auto it = files.find(points);
  if (it != files.end()) return it->second;
  const fs::path dir = fs::temp_directory_path() / "slipnav_perception_bench";
  fs::create_directories(dir);
  const std::string path = (dir / ("field-" + std::to_string(points) + ".pcd")).string();
  // A field of ramps, ridges, valleys and steps, with a sensor pose every 2.5 m: the length (and the
  // area) grows with the point count, as for a real recorded terrain. ~22 k points per metre.
  const slipnav::maps::GeneratedScene s = slipnav::maps::MakeTerrainField(std::max(5.0, static_cast<double>(points) / 22000.0));
  slipnav::perception::Cloud c;
  c.points = slipnav::maps::SampleLidar(s.truth, s.sensors, s.lidar, 1).points_W;
  c.points.resize(std::min<std::size_t>(c.points.size(), static_cast<std::size_t>(points)));
  slipnav::perception::WritePcd(path, c, "binary");
  files[points] = path;
  return path;
}

// Every figure but the two-thread streams' is on one thread (the PCL chain's normals use OpenMP).
slipnav::perception::PerceptionConfig OneThread() {
  slipnav::perception::PerceptionConfig c;
  c.threads = 1;
  return c;
}

// The pipeline's stages summed over iterations, and their counters [ms per iteration].
struct Stages {
  slipnav::perception::StageTimes sum;
  void Add(const slipnav::perception::StageTimes& t) {
    sum.level += t.level;
    sum.voxelize += t.voxelize;
    sum.normals += t.normals;
    sum.grow += t.grow;
    sum.refine += t.refine;
    sum.boundaries += t.boundaries + t.edges;
  }
  void Report(benchmark::State& state) const {
    const double n = static_cast<double>(state.iterations());
    state.counters["level_ms"] = 1e3 * sum.level / n;
    state.counters["voxels_ms"] = 1e3 * sum.voxelize / n;
    state.counters["normals_ms"] = 1e3 * sum.normals / n;
    state.counters["grow_ms"] = 1e3 * sum.grow / n;
    state.counters["refit_ms"] = 1e3 * sum.refine / n;
    state.counters["bound_edge_ms"] = 1e3 * sum.boundaries / n;
  }
};

// One-shot, as a fresh process does it: read, segment, write the OctoMap, from memory the kernel
// has to provide; the counters of the generated and the real files.
void OneShot(benchmark::State& state, const std::string& file, const slipnav::perception::PerceptionConfig& config) {
  const std::string bt = (fs::temp_directory_path() / "slipnav_perception_bench_one_shot.bt").string();
  Stages stages;
  std::size_t points = 0, surfaces = 0, edges = 0;
  std::int64_t voxels = 0;
  double read_s = 0.0, octomap_s = 0.0, total_s = 0.0;
  for (auto _ : state) {
    StartCold(state);
    const auto t0 = std::chrono::steady_clock::now();
    const slipnav::perception::Cloud c = slipnav::perception::ReadCloud(file);
    const auto t1 = std::chrono::steady_clock::now();
    const slipnav::perception::SegmentResult r = slipnav::perception::SegmentCloud(c, config);
    const auto t2 = std::chrono::steady_clock::now();
    slipnav::maps::io::WriteOccupancyBt(bt, r.occupancy);
    const auto t3 = std::chrono::steady_clock::now();
    read_s += std::chrono::duration<double>(t1 - t0).count();
    octomap_s += std::chrono::duration<double>(t3 - t2).count();
    total_s += std::chrono::duration<double>(t3 - t0).count();
    stages.Add(r.times);
    points = c.points.size();
    surfaces = r.map.surfaces().size();
    edges = r.map.edges().size();
    voxels = r.voxels;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(points);
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["ns_per_point"] = 1e9 * total_s / n / static_cast<double>(points);
  state.SetComplexityN(static_cast<benchmark::IterationCount>(points));
  state.counters["read_ms"] = 1e3 * read_s / n;
  stages.Report(state);
  state.counters["octomap_ms"] = 1e3 * octomap_s / n;
  state.counters["surfaces"] = static_cast<double>(surfaces);
  state.counters["edges"] = static_cast<double>(edges);
  state.counters["voxels"] = static_cast<double>(voxels);
}

void BM_SlipnavFileToTerrainMap(benchmark::State& state) { OneShot(state, SceneFile(state.range(0)), OneThread()); }

// A stream of clouds (a mapping loop): the cloud is in memory and one Segmenter and one result are
// kept across iterations, so after the first call the pipeline runs in memory it already holds.
void SlipnavStream(benchmark::State& state, int threads) {
  const std::string file = SceneFile(state.range(0));
  const std::string bt = file + ".bt";
  const slipnav::perception::Cloud c = slipnav::perception::ReadCloud(file);
  slipnav::perception::PerceptionConfig config;
  config.threads = threads;
  slipnav::perception::Segmenter segmenter(config);
  slipnav::perception::SegmentResult r;
  segmenter.Segment(c, &r);  // the first call allocates
  double total_s = 0.0;
  Stages stages;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    segmenter.Segment(c, &r);
    slipnav::maps::io::WriteOccupancyBt(bt, r.occupancy);
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stages.Add(r.times);
  }
  const double n = static_cast<double>(state.iterations());
  stages.Report(state);
  const double points = static_cast<double>(c.points.size());
  state.counters["points"] = points;
  state.counters["points_per_s"] = benchmark::Counter(points, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["ns_per_point"] = 1e9 * total_s / n / points;
  state.counters["kept_MB"] = static_cast<double>(segmenter.RetainedBytes()) / 1e6;
  state.counters["voxels"] = static_cast<double>(r.voxels);
  state.counters["ns_per_voxel"] = 1e9 * total_s / n / static_cast<double>(r.voxels);
  state.SetComplexityN(static_cast<benchmark::IterationCount>(c.points.size()));
}
void BM_SlipnavStream(benchmark::State& state) { SlipnavStream(state, 1); }
// The same on two threads (the per-voxel stages and the neighbour lists; the rest stays serial).
void BM_SlipnavStreamTwoThreads(benchmark::State& state) { SlipnavStream(state, 2); }

// The plain PCL chain on a file: loadPCDFile → VoxelGrid 5 cm → NormalEstimationOMP k = 20 →
// RegionGrowing. Invalid returns — NaN, and the (0, 0, 0) an organized scan stores for no return — are
// removed first, as slipnav's readers drop them.
struct PclChainResult {
  std::size_t points{0}, clusters{0};
};
PclChainResult RunPclChain(const std::string& file) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr raw(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::io::loadPCDFile(file, *raw);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::Indices valid;
  pcl::removeNaNFromPointCloud(*raw, *cloud, valid);
  cloud->erase(std::remove_if(cloud->begin(), cloud->end(),
                              [](const pcl::PointXYZ& p) { return p.x == 0.0f && p.y == 0.0f && p.z == 0.0f; }),
               cloud->end());
  pcl::PointCloud<pcl::PointXYZ>::Ptr down(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(cloud);
  vg.setLeafSize(0.05f, 0.05f, 0.05f);
  vg.filter(*down);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(down);
  ne.setSearchMethod(tree);
  ne.setKSearch(20);
  ne.compute(*normals);
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setMinClusterSize(50);
  rg.setSearchMethod(tree);
  rg.setNumberOfNeighbours(20);
  rg.setInputCloud(down);
  rg.setInputNormals(normals);
  rg.setSmoothnessThreshold(static_cast<float>(5.0 / 180.0 * M_PI));
  rg.setCurvatureThreshold(0.05f);
  std::vector<pcl::PointIndices> out;
  rg.extract(out);
  return {cloud->size(), out.size()};
}

// The PCL chain, one-shot as slipnav's is.
void PclChainRuns(benchmark::State& state, const std::string& file) {
  std::size_t points = 0, clusters = 0;
  for (auto _ : state) {
    StartCold(state);
    const PclChainResult res = RunPclChain(file);
    points = res.points;
    clusters = res.clusters;
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["clusters"] = static_cast<double>(clusters);
}

void BM_PlainPclChain(benchmark::State& state) { PclChainRuns(state, SceneFile(state.range(0))); }

// The real recorded clouds: (benchmark name, file under the realdata folder).
struct RealCloud {
  const char* name;
  const char* file;
};
constexpr RealCloud kRealClouds[] = {{"ouster128_campus_road", "ouster128_campus_road/000002.pcd"},
                                     {"hdl32_outdoor_scan", "hdl32_outdoor_scan/251370668.pcd"},
                                     {"drc_tilted_steps", "drc_tilted_steps/tilted-steps.pcd"},
                                     {"drc_terrain_med", "drc_terrain_med/terrain_med.pcd"}};

std::string RealDataDir() {
  if (const char* env = std::getenv("SLIPNAV_REALDATA"); env && *env) return env;
  return SLIPNAV_DEFAULT_REALDATA_DIR;
}

slipnav::perception::PerceptionConfig AutoUp() {
  slipnav::perception::PerceptionConfig c = OneThread();
  c.gravity = slipnav::perception::ParseGravity("auto");
  return c;
}

void BM_RealOneShot(benchmark::State& state, const std::string& file) { OneShot(state, file, AutoUp()); }

// `at_final_voxel`: the stream started at the voxel the first scan coarsened to (CoarsenedTo), as
// a stream of one sparse sensor's scans can be; the same map, without the finer voxels' passes.
void BM_RealStream(benchmark::State& state, const std::string& file, int threads, bool at_final_voxel) {
  const slipnav::perception::Cloud c = slipnav::perception::ReadCloud(file);
  slipnav::perception::SegmentResult r = slipnav::perception::SegmentCloud(c, AutoUp());
  slipnav::perception::PerceptionConfig kept;
  if (at_final_voxel) kept = slipnav::perception::CoarsenedTo(kept, r.voxel_m);
  kept.threads = threads;
  kept.gravity.mode = slipnav::perception::Gravity::Mode::kUp;
  kept.gravity.up = r.up_in_cloud;
  slipnav::perception::Segmenter segmenter(kept);
  segmenter.Segment(c, &r);  // the first call allocates
  Stages stages;
  for (auto _ : state) {
    segmenter.Segment(c, &r);
    stages.Add(r.times);
  }
  stages.Report(state);
  state.counters["points"] = static_cast<double>(c.points.size());
  state.counters["surfaces"] = static_cast<double>(r.map.surfaces().size());
}

// A mapping node's first scan: the cloud in memory (as a message delivers it), a new Segmenter
// with the up direction found automatically, on two threads, in memory the kernel has to provide.
void BM_RealFirstScan(benchmark::State& state, const std::string& file) {
  const slipnav::perception::Cloud c = slipnav::perception::ReadCloud(file);
  slipnav::perception::PerceptionConfig config = AutoUp();
  config.threads = 2;
  Stages stages;
  for (auto _ : state) {
    StartCold(state);
    slipnav::perception::Segmenter segmenter(config);
    slipnav::perception::SegmentResult r;
    segmenter.Segment(c, &r);
    stages.Add(r.times);
  }
  stages.Report(state);
  state.counters["points"] = static_cast<double>(c.points.size());
}

void BM_RealPlainPclChain(benchmark::State& state, const std::string& file) { PclChainRuns(state, file); }

void RegisterRealClouds() {
  const std::string dir = RealDataDir();
  for (const RealCloud& rc : kRealClouds) {
    const std::string file = dir + "/" + rc.file;
    if (!fs::exists(file)) continue;
    benchmark::RegisterBenchmark((std::string("BM_RealOneShot/") + rc.name).c_str(), &BM_RealOneShot, file)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("BM_RealFirstScan/") + rc.name + "/threads:2").c_str(), &BM_RealFirstScan,
                                 file)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    // The stream on one thread (what every other figure uses) and on two, and both started at the
    // scan's final voxel.
    for (const bool at_final_voxel : {false, true})
      for (const int threads : {1, 2})
        benchmark::RegisterBenchmark((std::string("BM_RealStream/") + rc.name + "/threads:" + std::to_string(threads) +
                                      (at_final_voxel ? "/at_final_voxel" : ""))
                                         .c_str(),
                                     &BM_RealStream, file, threads, at_final_voxel)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    benchmark::RegisterBenchmark((std::string("BM_RealPlainPclChain/") + rc.name).c_str(), &BM_RealPlainPclChain, file)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
}

}  // namespace

// 100 k, 1 M and 4 M, and 2 M and 8 M between and beyond them: the cost per point across a factor of 80 in size, and
// Google Benchmark's least-squares fit of time = a·N (BigO, with its relative RMS).
void Sizes(benchmark::internal::Benchmark* b) {
  for (const long n : {100000L, 1000000L, 2000000L, 4000000L, 8000000L}) b->Arg(n);
  b->Unit(benchmark::kMillisecond)->UseRealTime()->Complexity(benchmark::oN);
}
BENCHMARK(BM_SlipnavFileToTerrainMap)->Apply(Sizes);
BENCHMARK(BM_SlipnavStream)->Apply(Sizes);
BENCHMARK(BM_SlipnavStreamTwoThreads)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PlainPclChain)->Arg(100000)->Arg(1000000)->Arg(4000000)->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char** argv) {
  RegisterRealClouds();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
