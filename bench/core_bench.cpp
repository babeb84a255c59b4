/// @file Per-tick cost of the controller library (docs/benchmarks.md, "Core per-tick work" and
/// "Scaling to 100 000 robots").
///
/// Configurations: N robots placed uniformly at random over a square of side 1.2 sqrt(N) m (about
/// 0.69 robots per m^2, so each robot has ~11 others within rho2), a fixed seed per N, re-seeded
/// deterministically until the graph is connected. Parameters: Table I, experiment 4 (rho1 = 0.7,
/// rho2 = 2.3, alpha = 0, alpha_bar = 1, kc = 1, kf = 1, ka = 0.1, R = 0.7, r = 0.4, ktheta = 5),
/// bounded law, unicycle robots, each with a goal. For the warm-started lambda2 the swarm also
/// drifts: 8 configurations, each robot 5 mm further along its own random heading than in the
/// previous one (v_max / 100 Hz), run through back and forth.
///
///   BM_CoordinatorTick      ComputeConnectivityTerms (dense below kSparseGraphMinRobots robots,
///                           sparse from there on): weights, log D, beta, resistances.
///   BM_TermsDense           AnalyzeGraphDense: the dense path at any N (the oracle).
///   BM_TermsSparse          AnalyzeGraphSparse: grid pairs, AMD LDL^T, selected inversion.
///   BM_Lambda2              Lambda2(Laplacian(...)): the dense eigen solver, including L.
///   BM_Lambda2SparseCold    Lambda2Sparse with no warm start: pairs, factor, Lanczos.
///   BM_Lambda2SparseWarm    Lambda2Sparse warm-started along the drifting swarm.
///   BM_CoordinatorTickWithLambda2  ComputeCoordinatorTerms along the drifting swarm: what the
///                           coordinator runs per frame (terms and lambda2, one factorization).
///   BM_Laplacian            Laplacian alone (part of the dense lambda2 and pseudo-inverse).
///   BM_PseudoInverse        LaplacianPseudoInverse(L): the full N x N L^+, L given.
///   BM_AgentTick            RobotCommand for one robot from the coordinator's terms (O(N)).
///   BM_AgentTickLambda2Max  The same with the lambda2-max law, which always takes the
///                           connectivity gradient (the bounded law skips it while D >= alpha_bar).
///   BM_AgentTickIndexed     The lambda2-max command from a prebuilt LocalIndex.
///   BM_LocalIndex           BuildLocalIndex: once per tick for a process computing many robots.
///   BM_Factor*              The sparse Cholesky alone on the reduced Laplacian (last robot
///                           grounded), ordering + symbolic + numeric: Eigen's AMD with
///                           SimplicialLDLT (what core uses) and SimplicialLLT, and, when the
///                           build found CHOLMOD (SuiteSparse), CHOLMOD's supernodal LL^T and
///                           simplicial LDL^T with its AMD: the comparison behind core's choice.
///
/// Counters: pose_frame_bytes and connectivity_bytes, the XCDR1 sizes of one PoseFrame and one
/// Connectivity message of the configuration, as Cyclone serializes them (see PoseFrameBytes).
///
/// Reproduce: ./build/bin/swarm_bench_core --benchmark_repetitions=5
///            --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "swarm/core/controller.hpp"
#include "swarm/core/graph.hpp"
#include "swarm/core/neighbour_grid.hpp"
#include "swarm/core/scenario.hpp"
#include "swarm/runtime/malloc_tuning.hpp"

#if SWARM_BENCH_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace {

constexpr std::uint64_t kBaseSeed = 20261214;
constexpr int kMaxAttempts = 1000;
constexpr int kDenseMaxRobots = 2048;  // the dense figures stop here (N^3)
constexpr int kDriftSteps = 8;
constexpr double kDriftStep_m = 0.005;

swarm::ControllerParams TableIParams(swarm::ConnectivityLaw law) {
  swarm::ControllerParams p;
  p.law = law;
  p.gains = {.kc = 1.0, .kf = 1.0, .ka = 0.1};
  p.bump = {.rho1_m = 0.7, .rho2_m = 2.3};
  p.connectivity = {.alpha = 0.0, .alpha_bar = 1.0};
  p.avoidance = {.R_m = 0.7, .r_m = 0.4};
  return p;
}

// True when the graph with an edge wherever d < rho2 (w > 0) is connected.
bool ReachesAll(const swarm::Positions& x, double rho2_m) {
  const Eigen::Index n = x.cols();
  std::vector<std::vector<int>> adjacent(static_cast<std::size_t>(n));
  for (const auto& [i, j] : swarm::NeighbourGrid(x, rho2_m).PairsWithin(rho2_m)) {
    adjacent[static_cast<std::size_t>(i)].push_back(j);
    adjacent[static_cast<std::size_t>(j)].push_back(i);
  }
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  std::vector<int> stack{0};
  seen[0] = 1;
  Eigen::Index count = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    for (const int j : adjacent[static_cast<std::size_t>(i)]) {
      if (seen[static_cast<std::size_t>(j)]) continue;
      seen[static_cast<std::size_t>(j)] = 1;
      ++count;
      stack.push_back(j);
    }
  }
  return count == n;
}

// Serialized sizes from idl/swarm.idl (XCDR1, alignment counted from the body's start), with the
// 4-byte encapsulation header and Cyclone's padding of the body to a multiple of 4. PoseFrame:
// tick, stamp (16), sequence length (4), then RobotPose {int32 id, 3 doubles, boolean}: 29 bytes
// for the first, 32 for each further one (the id realigns to 4, the doubles to 8). Connectivity:
// tick, stamp, connected, 4 doubles aligned to 8, sequence length: 60; EdgeFactor {int32, int32,
// double}: 20 for the first, 16 for each further one. Checked against Cyclone DDS 0.10.2
// (dds_takecdr of written samples) for 0, 1, 2, 7 and 1000 entries.
double PoseFrameBytes(Eigen::Index robots) { return 24.0 + 32.0 * static_cast<double>(robots); }
double ConnectivityBytes(std::size_t edges) {
  return edges == 0 ? 64.0 : 68.0 + 16.0 * static_cast<double>(edges);
}

/// One benchmark configuration: a connected random swarm of N unicycles with goals.
struct Fixture {
  std::uint64_t seed = 0;
  int attempt = 0;  // re-seeds needed before the configuration was connected
  swarm::Scenario scenario;
  std::vector<swarm::Pose2> poses;
  swarm::Positions positions;
  std::vector<swarm::Positions> drift;     // kDriftSteps configurations, 5 mm apart
  swarm::ConnectivityTerms terms;          // bounded law
  swarm::ConnectivityTerms terms_lambda2;  // lambda2-max law (same graph, log_det_scale = -1)
  Eigen::MatrixXd laplacian;               // only up to kDenseMaxRobots
  int agent = 0;                           // the robot with the most edges in transition
};

Fixture MakeFixture(int n) {
  Fixture f;
  const double side_m = 1.2 * std::sqrt(static_cast<double>(n));
  const swarm::ControllerParams params = TableIParams(swarm::ConnectivityLaw::kBounded);
  std::vector<double> heading_rad(static_cast<std::size_t>(n));
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    f.attempt = attempt;
    f.seed =
        kBaseSeed + 1000ULL * static_cast<std::uint64_t>(n) + static_cast<std::uint64_t>(attempt);
    std::mt19937_64 rng(f.seed);
    std::uniform_real_distribution<double> coord(0.0, side_m);
    std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
    f.poses.assign(static_cast<std::size_t>(n), {});
    for (swarm::Pose2& p : f.poses) {
      p.x_m = coord(rng);
      p.y_m = coord(rng);
      p.theta_rad = heading(rng);
    }
    for (double& h : heading_rad) h = heading(rng);
    f.positions = swarm::PositionsOf(f.poses);
    if (!ReachesAll(f.positions, params.bump.rho2_m)) continue;
    f.terms = swarm::ComputeConnectivityTerms(f.positions, params);
    if (f.terms.connected) break;
  }
  if (!f.terms.connected) {
    std::fprintf(stderr, "no connected configuration for N = %d in %d seeds\n", n, kMaxAttempts);
    std::exit(1);
  }
  f.terms_lambda2 = swarm::ComputeConnectivityTerms(
      f.positions, TableIParams(swarm::ConnectivityLaw::kLambda2Max));
  if (n <= kDenseMaxRobots) f.laplacian = swarm::Laplacian(f.positions, params.bump);
  for (int step = 0; step < kDriftSteps; ++step) {
    swarm::Positions x = f.positions;
    for (int k = 0; k < n; ++k) {
      const double h = heading_rad[static_cast<std::size_t>(k)];
      x.col(k) += step * kDriftStep_m * Eigen::Vector2d(std::cos(h), std::sin(h));
    }
    f.drift.push_back(std::move(x));
  }

  f.scenario.name = "bench_N" + std::to_string(n);
  f.scenario.model = swarm::RobotModel::kUnicycle;
  f.scenario.controller = params;
  f.scenario.unicycle = {.kp = 1.0, .ktheta = 5.0};
  for (int k = 0; k < n; ++k) {
    swarm::RobotSpec r;
    r.id = k;
    r.start = f.poses[static_cast<std::size_t>(k)];
    r.goal_m = f.positions.col(k) + Eigen::Vector2d(3.0, 1.0);  // a translated formation
    f.scenario.robots.push_back(r);
  }
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (const swarm::EdgeFactor& e : f.terms.edges) {
    ++degree[static_cast<std::size_t>(e.i)];
    ++degree[static_cast<std::size_t>(e.j)];
  }
  for (int k = 0; k < n; ++k) {
    if (degree[static_cast<std::size_t>(k)] > degree[static_cast<std::size_t>(f.agent)])
      f.agent = k;
  }
  return f;
}

const Fixture& FixtureFor(int n) {
  static std::map<int, Fixture> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, MakeFixture(n)).first;
  return it->second;
}

// Drift configuration of the i-th call: 0, 1, ..., 7, 6, ..., 1, 0, 1, ... (one step each time).
const swarm::Positions& DriftAt(const Fixture& f, std::int64_t call) {
  const std::int64_t period = 2 * (kDriftSteps - 1);
  const std::int64_t phase = call % period;
  return f.drift[static_cast<std::size_t>(phase < kDriftSteps ? phase : period - phase)];
}

void AddGraphCounters(benchmark::State& state, const Fixture& f) {
  state.counters["reseeds"] = f.attempt;  // seed = kBaseSeed + 1000 N + reseeds
  state.counters["edges_transition"] = static_cast<double>(f.terms.edges.size());
  state.counters["log_D"] = f.terms.log_det_m;
  state.counters["pose_frame_bytes"] = PoseFrameBytes(f.positions.cols());
  state.counters["connectivity_bytes"] = ConnectivityBytes(f.terms.edges.size());
}

// `terms(positions, params)` on the fixture's configuration, with the graph's counters.
template <typename Terms>
void TermsOf(benchmark::State& state, const Terms& terms) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto result = terms(f.positions, f.scenario.controller);
    benchmark::DoNotOptimize(result);
  }
  AddGraphCounters(state, f);
}

void BM_CoordinatorTick(benchmark::State& state) {
  TermsOf(state, [](const swarm::Positions& x, const swarm::ControllerParams& p) {
    return swarm::ComputeConnectivityTerms(x, p);
  });
}

void BM_TermsDense(benchmark::State& state) {
  TermsOf(state, [](const swarm::Positions& x, const swarm::ControllerParams& p) {
    return swarm::AnalyzeGraphDense(x, p.bump);
  });
}

void BM_TermsSparse(benchmark::State& state) {
  TermsOf(state, [](const swarm::Positions& x, const swarm::ControllerParams& p) {
    return swarm::AnalyzeGraphSparse(x, p.bump);
  });
}

void BM_Laplacian(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Eigen::MatrixXd l = swarm::Laplacian(f.positions, f.scenario.controller.bump);
    benchmark::DoNotOptimize(l.data());
    benchmark::ClobberMemory();
  }
}

void BM_Lambda2(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  double lambda2 = 0.0;
  for (auto _ : state) {
    lambda2 = swarm::Lambda2(swarm::Laplacian(f.positions, f.scenario.controller.bump));
    benchmark::DoNotOptimize(lambda2);
  }
  state.counters["lambda2"] = lambda2;
}

void BM_Lambda2SparseCold(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  double lambda2 = 0.0;
  swarm::Lambda2WarmStart last;
  for (auto _ : state) {
    last = {};
    lambda2 = swarm::Lambda2Sparse(f.positions, f.scenario.controller.bump, &last);
    benchmark::DoNotOptimize(lambda2);
  }
  state.counters["lambda2"] = lambda2;
  state.counters["solves"] = last.operator_applications;
  state.counters["converged"] = last.converged;
}

void BM_Lambda2SparseWarm(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  swarm::Lambda2WarmStart warm;
  swarm::Lambda2Sparse(f.drift[0], f.scenario.controller.bump, &warm);
  std::int64_t call = 1;
  std::int64_t solves = 0;
  bool converged = true;
  for (auto _ : state) {
    const double lambda2 =
        swarm::Lambda2Sparse(DriftAt(f, call++), f.scenario.controller.bump, &warm);
    benchmark::DoNotOptimize(lambda2);
    solves += warm.operator_applications;
    converged = converged && warm.converged;
  }
  state.counters["solves"] = static_cast<double>(solves) / static_cast<double>(call - 1);
  state.counters["converged"] = converged;
}

void BM_CoordinatorTickWithLambda2(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  const swarm::ControllerParams& params = f.scenario.controller;
  swarm::Lambda2WarmStart warm;
  swarm::ComputeCoordinatorTerms(f.drift[0], params, warm);
  std::int64_t call = 1;
  for (auto _ : state) {
    swarm::CoordinatorTerms t = swarm::ComputeCoordinatorTerms(DriftAt(f, call++), params, warm);
    benchmark::DoNotOptimize(t);
  }
  AddGraphCounters(state, f);
}

void BM_PseudoInverse(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Eigen::MatrixXd pinv = swarm::LaplacianPseudoInverse(f.laplacian);
    benchmark::DoNotOptimize(pinv.data());
    benchmark::ClobberMemory();
  }
}

void AgentCounters(benchmark::State& state, const Fixture& f,
                   const swarm::ConnectivityTerms& terms) {
  int own = 0;
  for (const swarm::EdgeFactor& e : terms.edges) own += (e.i == f.agent || e.j == f.agent);
  state.counters["agent_edges"] = own;
  state.counters["log_det_scale"] = terms.log_det_scale;
}

void AgentTick(benchmark::State& state, const Fixture& f, const swarm::Scenario& scenario,
               const swarm::ConnectivityTerms& terms) {
  for (auto _ : state) {
    swarm::Command c = swarm::RobotCommand(scenario, f.agent, f.poses, f.positions, terms);
    benchmark::DoNotOptimize(c);
  }
  AgentCounters(state, f, terms);
}

swarm::Scenario Lambda2MaxScenario(const Fixture& f) {
  swarm::Scenario scenario = f.scenario;
  scenario.controller.law = swarm::ConnectivityLaw::kLambda2Max;
  return scenario;
}

void BM_AgentTick(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  AgentTick(state, f, f.scenario, f.terms);
}

void BM_AgentTickLambda2Max(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  AgentTick(state, f, Lambda2MaxScenario(f), f.terms_lambda2);
}

void BM_AgentTickIndexed(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  const swarm::Scenario scenario = Lambda2MaxScenario(f);
  const swarm::LocalIndex index =
      swarm::BuildLocalIndex(f.positions, scenario.controller, f.terms_lambda2);
  for (auto _ : state) {
    swarm::Command c =
        swarm::RobotCommand(scenario, f.agent, f.poses, f.positions, f.terms_lambda2, index);
    benchmark::DoNotOptimize(c);
  }
  AgentCounters(state, f, f.terms_lambda2);
}

void BM_LocalIndex(benchmark::State& state) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    swarm::LocalIndex index =
        swarm::BuildLocalIndex(f.positions, f.scenario.controller, f.terms_lambda2);
    benchmark::DoNotOptimize(index);
  }
}

// The factorization alone, for the choice of library: the same reduced Laplacian for each.
template <typename Solver>
void Factor(benchmark::State& state, Solver& solver) {
  const Fixture& f = FixtureFor(static_cast<int>(state.range(0)));
  const Eigen::Index m = f.positions.cols() - 1;
  const Eigen::SparseMatrix<double> reduced =
      swarm::SparseLaplacian(f.positions, f.scenario.controller.bump).topLeftCorner(m, m);
  for (auto _ : state) {
    solver.compute(reduced);
    benchmark::DoNotOptimize(solver.info());
  }
  if (solver.info() != Eigen::Success) state.SkipWithError("factorization failed");
}

// Eigen's AMD on the symmetric matrix the simplicial factorizations hand their ordering, as core
// calls it (AMDOrdering's general overload would form A + A^T of it first).
struct SymmetricAmd {
  template <typename Matrix>
  void operator()(const Matrix& symmetric,
                  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>& perm) const {
    Eigen::AMDOrdering<int>()(symmetric.template selfadjointView<Eigen::Lower>(), perm);
  }
};

void BM_FactorEigenLdlt(benchmark::State& state) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, SymmetricAmd> s;
  Factor(state, s);
}

void BM_FactorEigenLlt(benchmark::State& state) {
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, SymmetricAmd> s;
  Factor(state, s);
}

#if SWARM_BENCH_CHOLMOD
// CHOLMOD with AMD only (its default may also try METIS where the library was built with it).
template <typename Solver>
void FactorCholmod(benchmark::State& state) {
  Solver s;
  s.cholmod().nmethods = 1;
  s.cholmod().method[0].ordering = CHOLMOD_AMD;
  Factor(state, s);
}

void BM_FactorCholmodSupernodal(benchmark::State& state) {
  FactorCholmod<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>(state);
}

void BM_FactorCholmodSimplicialLdlt(benchmark::State& state) {
  FactorCholmod<Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>>(state);
}
#endif

// The sizes of the first table (docs/benchmarks.md, "Core per-tick work").
void Sizes(benchmark::internal::Benchmark* b) {
  for (int n : {4, 16, 64, 256, 1024}) b->Arg(n);
  b->ArgName("N");
}

// The growth table's sizes; the dense path stops at kDenseMaxRobots.
void Growth(benchmark::internal::Benchmark* b) {
  for (int n : {64, 256, 1024, 4096, 10000, 30000, 100000}) b->Arg(n);
  b->ArgName("N");
}
void GrowthDense(benchmark::internal::Benchmark* b) {
  for (int n : {64, 256, 1024, 2048}) b->Arg(n);
  b->ArgName("N");
}
// Where the sparse path overtakes the dense one (kSparseGraphMinRobots).
void Crossover(benchmark::internal::Benchmark* b) {
  for (int n : {8, 16, 32, 48, 96, 128, 192}) b->Arg(n);
  b->ArgName("N");
}
void SizesAndGrowth(benchmark::internal::Benchmark* b) {
  for (int n : {4, 16, 64, 256, 1024, 4096, 10000, 30000, 100000}) b->Arg(n);
  b->ArgName("N");
}

BENCHMARK(BM_CoordinatorTick)->Apply(SizesAndGrowth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TermsDense)->Apply(Crossover)->Apply(GrowthDense)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TermsSparse)->Apply(Crossover)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Laplacian)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lambda2)->Apply(Sizes)->Arg(2048)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lambda2SparseCold)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Lambda2SparseWarm)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CoordinatorTickWithLambda2)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PseudoInverse)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AgentTick)->Apply(SizesAndGrowth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AgentTickLambda2Max)->Apply(SizesAndGrowth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AgentTickIndexed)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LocalIndex)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FactorEigenLdlt)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FactorEigenLlt)->Apply(Growth)->Unit(benchmark::kMicrosecond);
#if SWARM_BENCH_CHOLMOD
BENCHMARK(BM_FactorCholmodSupernodal)->Apply(Growth)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FactorCholmodSimplicialLdlt)->Apply(Growth)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

int main(int argc, char** argv) {
  // The processes' malloc settings: without them the order of the benchmarks decided whether a
  // tick's large blocks were returned to the system and faulted in again every iteration.
  swarm::runtime::TuneMalloc();
  benchmark::AddCustomContext("swarm_compiler", SWARM_BENCH_COMPILER);
  benchmark::AddCustomContext("swarm_build_type", SWARM_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("swarm_cxx_flags", SWARM_BENCH_FLAGS);
  benchmark::AddCustomContext("eigen_version", std::to_string(EIGEN_WORLD_VERSION) + "." +
                                                   std::to_string(EIGEN_MAJOR_VERSION) + "." +
                                                   std::to_string(EIGEN_MINOR_VERSION));
  benchmark::AddCustomContext("sparse_graph_min_robots",
                              std::to_string(swarm::kSparseGraphMinRobots));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
