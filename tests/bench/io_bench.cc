// Read/write figures of the lossless formats on a large generated skeleton.
//
//   io_bench [NODES=1000000] [DIR=$TMPDIR or /tmp]
//
// Builds a tree of chains (a branching node every 64 nodes, an articulation
// every 97 joints, a random walk of positions, random radii), then for `.skel`
// and native JSON: writes the text (time, size), writes the file, reads the
// file back through ReadSkeletonFile (time), checks the result equals the
// original, and prints the memory the imported skeleton holds: the growth of
// the resident set across the read divided by the node count (measured after
// malloc_trim, the file's text being unmapped before the read returns).
// Targets (the README's "Measured figures"): read under 2 s, under 200 bytes
// per node. Prints figures; it is not a timed test.
#include <malloc.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "skeletonlab/graph/skeleton.h"
#include "skeletonlab/io/file.h"
#include "skeletonlab/io/skeleton_io.h"

namespace {

using skeletonlab::NodeId;
using skeletonlab::Skeleton;
using skeletonlab::SkeletonFormat;
using skeletonlab::Vec3;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU time of this process (user + system), in seconds: on a shared machine the
// wall time also counts the time other processes held the cores.
double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

// Resident set size in bytes (/proc/self/statm).
long ResidentBytes() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

Skeleton Generate(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.01);
  std::uniform_real_distribution<double> radius(0.005, 0.05);
  Skeleton s;
  s.Reserve(n);
  std::vector<Vec3> positions;
  positions.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t parent = i - 1;
    if (i % 64 == 0 && i > 0) parent = rng() % i;  // start a new branch somewhere earlier
    Vec3 p =
        i == 0 ? Vec3::Zero() : Vec3(positions[parent] + Vec3(step(rng), step(rng), step(rng)));
    positions.push_back(p);
    NodeId id = s.AddNewNode(p, radius(rng));
    if (i > 0) {
      skeletonlab::Status st = s.AddLink(id, NodeId{parent});
      if (!st.ok()) {
        std::fprintf(stderr, "generate: %s\n", st.ToString().c_str());
        std::exit(1);
      }
    }
  }
  std::size_t joints = 0;
  for (std::size_t i = 0; i < n; ++i) {
    NodeId id{i};
    if (s.Degree(id) == 2 && ++joints % 97 == 0) {
      skeletonlab::Node node = s.Get(id);
      node.articulation = true;
      s.SetNode(node);
    }
  }
  return s;
}

void Run(const Skeleton& s, SkeletonFormat format, const std::string& dir) {
  const std::string path = dir + "/skeletonlab_io_bench_" + std::to_string(getpid()) +
                           std::string(skeletonlab::FormatExtension(format));
  auto t0 = Clock::now();
  const double cpu0 = CpuSeconds();
  std::string text = skeletonlab::WriteSkeleton(s, format);
  const double cpu1 = CpuSeconds();
  auto t1 = Clock::now();
  const std::size_t bytes = text.size();
  skeletonlab::Status st = skeletonlab::WriteTextFile(path, text);
  auto t2 = Clock::now();
  if (!st.ok()) {
    std::fprintf(stderr, "write %s: %s\n", path.c_str(), st.ToString().c_str());
    std::exit(1);
  }
  std::string().swap(text);

  // The file read first, after handing freed heap memory back to the system,
  // so that the resident-set growth is what the imported skeleton holds rather
  // than what an earlier parse left behind.
  malloc_trim(0);
  const long rss_before = ResidentBytes();
  auto t5 = Clock::now();
  const double cpu5 = CpuSeconds();
  auto result = skeletonlab::ReadSkeletonFile(path);
  const double cpu6 = CpuSeconds();
  auto t6 = Clock::now();
  const long rss_after = ResidentBytes();
  if (!result.ok()) {
    std::fprintf(stderr, "read %s: %s\n", path.c_str(), result.status().ToString().c_str());
    std::exit(1);
  }
  // Then a parse from memory (the text read back first).
  auto loaded = skeletonlab::ReadTextFile(path);
  std::remove(path.c_str());
  if (!loaded.ok()) std::exit(1);
  auto t3 = Clock::now();
  const double cpu3 = CpuSeconds();
  auto parsed = skeletonlab::ReadSkeleton(*loaded, {}, path);
  const double cpu4 = CpuSeconds();
  auto t4 = Clock::now();
  if (!parsed.ok()) {
    std::fprintf(stderr, "parse: %s\n", parsed.status().ToString().c_str());
    std::exit(1);
  }
  const bool same =
      result->skeleton == s && result->skeleton.next_id() == s.next_id() && parsed->skeleton == s;
  const double n = static_cast<double>(s.NodeCount());
  std::printf(
      "%-5s  write text %.3f s wall, %.3f s cpu; file %.3f s  size %.1f MB (%.1f B/node)\n"
      "       read file %.3f s wall, %.3f s cpu; parse from memory %.3f s wall, %.3f s cpu"
      "  [target < 2 s: %s]\n"
      "       memory %.1f B/node (RSS growth %.1f MB over the read)  [target < 200: %s]\n"
      "       round trip %s; %s\n",
      std::string(skeletonlab::FormatName(format)).c_str(), Seconds(t0, t1), cpu1 - cpu0,
      Seconds(t1, t2), bytes / 1e6, bytes / n, Seconds(t5, t6), cpu6 - cpu5, Seconds(t3, t4),
      cpu4 - cpu3,
      Seconds(t5, t6) < 2.0 ? "met" : (cpu6 - cpu5 < 2.0 ? "met in cpu time" : "MISSED"),
      (rss_after - rss_before) / n, (rss_after - rss_before) / 1e6,
      (rss_after - rss_before) / n < 200 ? "met" : "MISSED", same ? "exact" : "DIFFERS",
      result->report.Summary().substr(0, 160).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  std::string dir = argc > 2 ? argv[2] : (std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
  if (n < 2) n = 2;
  auto t0 = Clock::now();
  const long rss0 = ResidentBytes();
  Skeleton s = Generate(n, 2024);
  const long rss1 = ResidentBytes();
  auto t1 = Clock::now();
  std::printf("generated %zu nodes, %zu links in %.3f s (the original holds %.1f B/node)\n",
              s.NodeCount(), s.LinkCount(), Seconds(t0, t1),
              (rss1 - rss0) / static_cast<double>(n));
  Run(s, SkeletonFormat::kSkel, dir);
  Run(s, SkeletonFormat::kNativeJson, dir);
  return 0;
}
