#pragma once
/// @file
/// Conflict-free SE(2) plans for several parts on one array (issue 28, item 3): prioritized
/// planning over space-time reservations of each part's footprint plus a clearance, one
/// PosePath per part for a PathTracker.
///
/// **The algorithm.** Each part alone is planned first (its time alone, for the makespan
/// ratio and for the order). Then the parts are planned one after another in priority order
/// (PlanOrder; by default from the alone paths: a part before those whose way passes its
/// start, after those whose way passes its goal, else longest first), each by A* in space-time
/// (x, y, yaw, t) around the paths of the parts planned before it, which it must keep
/// `clearance` from at every instant; a part that arrived stays reserved at its goal for
/// ever. A part that finds no path is moved to the front of the order and the plan starts
/// again (at most `maxRestarts` times): prioritized planning with re-prioritization
/// (Bennewitz, Burgard and Thrun 2002 search the orders; moving the failed part first is the
/// simplest deterministic step of that search). Deterministic: ties broken by insertion
/// order; the order samples below draw from a seeded Rng.
///
/// **Order samples** (MultiPartPlanOptions::orderSamples). The first order (kDependencies) is
/// one guess; after its attempt (with its re-prioritizations and repairs) up to orderSamples
/// random first orders (seeded Rng, never one tried) are each attempted the same way, within
/// maxSampleExpansions together (and the plan's maxExpansionsTotal), each within
/// maxExpansionsPerSample: where the first attempt failed, until one solves; where it solved
/// more than sampleAboveRatio times the longest time alone (some part waited or went round),
/// until one is within it, keeping the smallest makespan (Bennewitz, Burgard and Thrun 2002 search
/// the orders by hill climbing; random restarts are the simplest form). A failure keeps the first
/// attempt's status; an exhausted joint search of a pair alone (kInfeasiblePair) ends the samples,
/// since no order changes it.
///
/// **Step aside.** Prioritized planning fixes a part's path before the later parts are
/// planned, so a later part standing in its way can only dodge it in time, never make it
/// wait. Where a part finds no path, before re-prioritizing, it tries to park (detail::
/// stepAside(), at most MultiPartPlanOptions::maxParkings poses per earlier part its way
/// alone crosses): to a nearby pose clear of that earlier part's start and goal, planned
/// around the parts before that one; the earlier part and those between are re-planned around
/// it parked; then it goes on from there, waiting as long as it needs (one path, two legs).
/// Incomplete, as prioritized planning is. Priority-based search (PBS, Ma et al. 2019: a
/// depth-first search over partial priority orders, each part planned around those above it)
/// was built after the re-prioritizations and solved no task more on the measured sets
/// (docs/design.md; in the history of this file): the failures left are ones no priority
/// order solves.
///
/// **Joint repair** (detail::JointSearch, detail::jointRepair()). Where the step-aside fails
/// too, the failed part and an earlier part whose path its way alone crosses (at most two such
/// blockers, highest priority first; if none crosses, the highest earlier parts) are searched
/// jointly: A* over the pair's joint lattice state around the paths of every other earlier
/// part, which stay as they were; on success the blocker's path is replaced and the later
/// parts are planned around both. This is Standley's independence detection (2010) in its
/// simplest form: parts are planned apart, a conflict is first resolved by re-planning one
/// around the other (the priorities, the re-prioritizations, the step-aside), and only when
/// that fails are the two merged into one agent searched in their joint space, the merge step
/// of Sharon et al.'s meta-agent CBS (2012). Merged on failure rather than after a number of
/// conflicts (MA-CBS's threshold), because prioritized planning has by then tried what one
/// order can do; the pair is not kept merged for the restarts (MA-CBS keeps it: planning the
/// merged pair first on a restart was measured, 9 of 20 three-part tasks either way, at 1.5x
/// the time, and left out). A joint move is one move of each part (a lattice move, the move
/// onto or off its exact goal, or staying), both lasting the longer one's time steps (the
/// shorter is stretched: slower, within the caps); both staying is a wait, only until the
/// other parts have arrived. Cost: time until both rest at their goals; heuristic: the
/// larger of the two parts' exact times to their goals alone (Dijkstra from each goal over
/// the part's own moves, which cost the same both ways), consistent, so the search returns
/// the pair's earliest joint arrival. The sweep between two moving parts uses their points'
/// relative speed |v_a - v_b| + |omega_a| R_a + |omega_b| R_b; their gap at a joint state is
/// cached (it does not depend on time). With no other part (two parts; or any pair alone)
/// the world is static, states are keyed without time and the joint state space is finite:
/// an exhausted search proves that the pair cannot reach its goals together with these
/// synchronized joint moves (each joint move starts both parts' moves at once and stretches the
/// shorter to the longer; a plan in which one part starts a move while the other is inside one,
/// or that passes within sweptTolerance below the clearance, is not among them):
/// PlanStatus::kInfeasiblePair, not a deadlock. It is not a proof that no plan of the
/// prioritized planner's kind exists, let alone one in the plane. Complete, in that sense, for
/// two parts; for three or more the group repair below merges a third. Budgeted
/// (MultiPartPlanOptions::maxJointExpansions per pair alone, a tenth of it around other parts,
/// counted in the plan's total; a joint expansion tries some 28 x 28 joint moves, tens of
/// single-part expansions' time); kBudget names the failed part and its blocker. Deterministic
/// (ties by insertion order); the per-expansion move lists and sweep memos are reused, the node
/// store and hash maps grow as the single search's do. Measured
/// (`many_parts --plan-only --threads 1`, seed 1, 20 tasks a scenario, clang 14 -O3 on one
/// core of the shared 2-core AMD EPYC; docs/design.md, "Planning"): solved 8 -> 18 of 20 on
/// the 8x8 array with 2 parts (the other 2 without a synchronized joint path), 6 -> 10 with 3,
/// 18 -> 18 on the 16x16 array with 4, 0 -> 0 with 8; plan time median 0.22 / 0.28 / 0.88 /
/// 10 s, the newly solved tasks' makespan ratios up to 1.9. With the lattice heuristic and the
/// order samples since: 18 / 10 / 19 / 0, makespan ratio max 1.90 / 1.67 / 1.67.
///
/// **Group repair** (detail::groupRepair(), the same detail::JointSearch over three parts).
/// With three or more parts, where the pair repair fails too, the failed part is merged with
/// the two parts its way alone conflicts with most (instants within the clearance of an
/// earlier part's path or a later part's way alone; ties: the higher priority), the merge of
/// MA-CBS / independence detection one part further; the three are searched jointly around the
/// paths of the earlier parts outside the group (which stay), then the parts after are planned
/// around them all (the order becomes: the earlier parts outside, the group, the rest). The
/// joint state is the three parts' lattice states (one 64-bit key: each part's dense
/// LatticeDistances index in a mixed radix, and the time step), a joint move one move of each
/// part, up to 28^3, enumerated part by part and cut as soon as a part's new state cannot reach
/// its goal alone or comes within the clearance of a part already chosen (the gaps of each pair
/// of moves looked up once per expansion); cost and heuristic as the pair's (the largest of the
/// exact per-part times: the cost is the last arrival, so the sum would not be admissible).
/// A group of three with no other part around that exhausts its search is
/// PlanStatus::kInfeasibleGroup (a proof for synchronized joint moves only, as the pair's);
/// a search of the three alone does not depend on the order, so its result is kept for the
/// plan's later attempts (restarts, samples) and not repeated. Budgeted by
/// MultiPartPlanOptions::maxGroupExpansions (100 000 a group alone, a hundredth around other
/// parts, in the plan's total; and at most 10 joint states stored per expansion of it); kBudget
/// names the group. Measured (many_parts --plan-only, seed 1, clang -O3, one core): 100 000 group
/// expansions of three 8x8 parts alone take 3-6 s and 62 MB peak (the whole plan-only run of
/// hex8_3parts); docs/design.md has what it bought.
///
/// **The lattice**, per part, anchored at its start: positions start + h (i, j) for the
/// position step h; headings start.yaw + k psi for the heading step psi rounded so that a
/// whole number of steps makes a turn divisible by the footprint's symmetry order n (states
/// whose headings differ by 2 pi / n are one state); times startTime + m dt. Moves: wait one
/// time step; one of the 8 position neighbours and/or one heading step either way (26 moves;
/// a disc, continuous symmetry, keeps its heading: 8), each lasting the fewest whole time
/// steps that keep |v| <= maxLinearSpeed and |omega| <= maxAngularSpeed; from a node within
/// two position steps of the goal in x and in y (one would leave a goal at its region's
/// edge without a node to come from: measured, 1 part in 160) and one heading step of an
/// equivalent goal heading, a last move straight to the exact goal pose (the nearest
/// equivalent heading).
/// Cost: time. Heuristic (PlanHeuristic::kLattice, the default): the part's exact time to its
/// goal on its lattice with no other part on the array (detail::LatticeDistances, a backward
/// Dijkstra over its own moves, built once per part and shared by its searches and its joint
/// ones), the cost of a relaxed problem, so admissible and consistent: A* returns the earliest
/// arrival on the lattice, and a state from which the part cannot reach its goal even alone is
/// never pushed. The straight-line bound max(|p - goal| / v, |heading error up to symmetry| /
/// omega) (kStraightLine) misses that a diagonal or a turn costs whole time steps (a half
/// spacing takes 4 steps straight, 5 diagonally at many_parts' caps): the lattice one cut the
/// median expansions of many_parts' plans by a quarter to a half (docs/design.md, "Planning"). Once
/// every earlier part has arrived the world is static: states later than that are keyed without
/// their time, so the search space is finite and an exhausted search is a proof (on the lattice)
/// that no path exists.
///
/// **The sweep between samples** (why a move cannot jump through a conflict). Along a move the
/// gap g(t) between two footprints (shapeDistance()) changes at most as fast as their points
/// move relative to each other, V = |v_a| + |omega_a| R_a + |v_b| + |omega_b| R_b (this move's
/// speeds, the other path's largest ones until it ends, 0 after; R the bounding radii). So
/// between samples g(t_a) and g(t_b), both >= the clearance c, the gap is at least
/// (g(t_a) + g(t_b) - V (t_b - t_a)) / 2. A move is checked at its two ends (cached per lattice
/// state: every move out of a state shares its first sample) and, wherever that bound falls
/// below c, at the midpoint of the interval, recursively, down to intervals of
/// V (t_b - t_a) <= 2 eta (eta = sweptTolerance), whose bound is c - eta. So every instant
/// of a plan keeps g >= c - eta, and g >= c wherever the parts do not pass within eta of the
/// clearance. Far apart, the two end samples settle a move; cheap lower bounds (the centres'
/// distance minus both bounding radii, each outline against the other's bounding circle)
/// replace the exact distance where they already exceed c. Moves are checked lazily, when
/// A* expands the state they lead to (most states found are never expanded).
///
/// **Streams.** planPartAround() plans one part around fixed reservations (the parts already
/// moving keep their paths): a newly fed part of a stream, or one part re-planned around all
/// the others; either keeps a conflict-free set so (examples/many_parts.cpp's sorting).
///
/// **Re-planning.** A part that falls behind its plan by more than a bound (its
/// PathTracker::error() at the controller's time) makes the caller re-plan every part from
/// the measured poses at that time: replanMultiPart() (planMultiPart() with the starts
/// replaced and the paths starting at that time), then a new PathTracker per part on the new
/// paths. The measured poses must hold the clearance; if a lagging part already broke it, the
/// plan is kInfeasibleStart and the caller holds the parts.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <queue>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"
#include "deltaarray/core/pose.hpp"
#include "deltaarray/core/pose_path.hpp"
#include "deltaarray/core/random.hpp"
#include "deltaarray/core/ranges.hpp"
#include "deltaarray/core/types.hpp"
#include "deltaarray/geometry/shape.hpp"
#include "deltaarray/geometry/shape_gap.hpp"
#include "deltaarray/sim/object.hpp"
#include "deltaarray/tasks/translation_task.hpp"

namespace deltaarray {

/// How a multi-part plan ended.
enum class PlanStatus {
  kSolved,           ///< every part has a conflict-free path to its goal
  kInfeasibleStart,  ///< a start outside its part's region, or two starts closer than the
                     ///< clearance (or overlapping)
  kInfeasibleGoal,   ///< a goal outside its part's region, two goals closer than the
                     ///< clearance, or a goal the part cannot reach even alone
  kBudget,           ///< a part found no path within its (or the total) expansion budget
  kDeadlock,         ///< a part has no path at all around the earlier parts' reservations
                     ///< (its goal or its way blocked by them for ever), in every order tried
                     ///< (re-prioritizations, step-asides and joint repairs)
  /// Two parts that cannot reach their goals together on their lattices with synchronized
  /// joint moves, even with no other part on the array: the joint search of the pair
  /// exhausted (a proof for those moves only, not for every lattice plan, nor in the plane).
  kInfeasiblePair,
  /// Three parts that cannot reach their goals together on their lattices with synchronized
  /// joint moves, even with no other part on the array: the group search of the three alone
  /// exhausted (detail::JointSearch; a proof for those moves only, as kInfeasiblePair's).
  kInfeasibleGroup,
};

/// "solved", "infeasible_start", "infeasible_goal", "budget", "deadlock", "infeasible_pair",
/// "infeasible_group".
inline const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kInfeasibleStart:
      return "infeasible_start";
    case PlanStatus::kInfeasibleGoal:
      return "infeasible_goal";
    case PlanStatus::kBudget:
      return "budget";
    case PlanStatus::kDeadlock:
      return "deadlock";
    case PlanStatus::kInfeasiblePair:
      return "infeasible_pair";
    case PlanStatus::kInfeasibleGroup:
      return "infeasible_group";
  }
  return "unknown";
}

/// The first priority order of a multi-part plan.
enum class PlanOrder {
  kLongestFirst,   ///< longest time alone first (ties: lower index): the part that sets the
                   ///< makespan gets the free array, the quick ones fit around it
  kShortestFirst,  ///< shortest time alone first
  kGiven,          ///< the parts' order
  /// From the paths alone: a part before those whose paths pass its start, after those
  /// whose paths pass its goal; otherwise (and in a cycle) longest first.
  kDependencies,
};

/// "longest_first", "shortest_first", "given", "dependencies".
inline const char* toString(PlanOrder o) {
  switch (o) {
    case PlanOrder::kLongestFirst:
      return "longest_first";
    case PlanOrder::kShortestFirst:
      return "shortest_first";
    case PlanOrder::kGiven:
      return "given";
    case PlanOrder::kDependencies:
      return "dependencies";
  }
  return "unknown";
}

/// The single-part search's lower bound of a state's time to its goal (every one admissible
/// and consistent, so each search returns the same earliest arrival; they differ in the
/// states expanded on the way).
enum class PlanHeuristic {
  /// The part's exact time to its goal on its lattice with no other part on the array
  /// (detail::LatticeDistances: a backward Dijkstra over its own moves, built once per part):
  /// counts the lattice's detours (a diagonal or a turn costs whole time steps; the region's
  /// edges).
  kLattice,
  /// max(|p - goal| / v, |heading error up to symmetry| / omega): the straight line.
  kStraightLine,
  kNone,  ///< 0: Dijkstra in space-time (for checks)
};

/// "lattice", "straight_line", "none".
inline const char* toString(PlanHeuristic h) {
  switch (h) {
    case PlanHeuristic::kLattice:
      return "lattice";
    case PlanHeuristic::kStraightLine:
      return "straight_line";
    case PlanHeuristic::kNone:
      return "none";
  }
  return "unknown";
}

/// One part of a multi-part plan.
struct PlanPart {
  /// The footprint, body frame at its centroid (ObjectSpec::footprintShape()); its
  /// symmetryOrder() makes headings 2 pi / n apart equivalent (at the goal and in the search).
  PlanarShape footprint;
  Pose2 start;  ///< world x, y (m), heading (rad)
  Pose2 goal;   ///< world x, y (m), heading (rad), reached up to the footprint's symmetry
  /// Where the centre may go, at every instant of the path (checked at the lattice nodes and
  /// midway along each move; the start and the goal must lie in it). The caller's choice:
  /// anyHeadingRegion(grid, spec, 0, ...), the disc of the footprint's bounding radius,
  /// keeps the whole footprint on the array at every heading; TaskRegion(grid, 0.5 R, kDisc)
  /// lets it overhang by up to half its radius (the measurements in docs/design.md use both).
  TaskRegion region;
};

/// Settings of planMultiPart(). The defaults suit the paper's array (spacing 37.5 mm) under
/// simulatedPoseControl() (a speed budget of 0.08 m/s, half of it for turning: 0.04 m/s, and
/// 0.04 m/s over the footprint's radius, 0.4-0.7 rad/s for the benchmark shapes; a
/// PathTracker with that budget has the caps PathTracker::maxLinearSpeed() and
/// maxAngularSpeed() to pass here).
struct MultiPartPlanOptions {
  /// Smallest gap between two footprints at every instant, m (>= 0; one grid spacing keeps
  /// every delta under at most one part). 0: touching is allowed, overlap is not.
  double clearance = 0.0375;
  double maxLinearSpeed = 0.04;   ///< a path's largest centre speed, m/s (> 0)
  double maxAngularSpeed = 0.5;   ///< a path's largest turn rate, rad/s (> 0)
  double positionStep = 0.01875;  ///< h, m (> 0): half a spacing
  /// psi, rad, in (0, pi / 2]; rounded down to 2 pi / (n m), n the symmetry order.
  double headingStep = kPi / 12.0;
  double timeStep = 0.25;  ///< dt, s (> 0)
  /// eta, m (> 0): the plan keeps every gap >= clearance - eta at every instant (the file
  /// comment); smaller costs more shapeGap() samples where parts pass close.
  double sweptTolerance = 0.5e-3;
  /// A* node expansions of one search (> 0), counting the states whose move in failed its
  /// lazy sweep (most of them where a part waits beside an earlier one: measured on a 16 x 16
  /// four-part task, 10 000-33 000 states closed in 100 000 expansions). Memory grows with
  /// it: about 0.7 kB an expansion (the lazy sweeps keep every state found; 68 MB peak at
  /// 100 000, measured). 200 000 solved fewer of many_parts' 16 x 16 four-part tasks (16
  /// against 18 of 20: the plan's total is spent sooner; docs/design.md).
  long maxExpansionsPerPart = 100000;
  /// Expansions of the whole plan (> 0): the searches alone, every part, every restart.
  long maxExpansionsTotal = 2000000;
  /// The first order. kDependencies solved as many random tasks as the best order, with the
  /// fewest restarts and expansions (docs/design.md, issue 28: 16 of 20 four-part tasks on
  /// the 16 x 16 array, against 13 longest first).
  PlanOrder order = PlanOrder::kDependencies;
  /// Re-prioritizations at most (>= 0); -1: the number of parts.
  int maxRestarts = -1;
  /// Parking poses a part that found no path tries per earlier part in its way (>= 0; the
  /// file comment's step-aside repair); 0: no repair.
  int maxParkings = 4;
  /// Expansions of one joint search of two parts alone (>= 0; the file comment's joint
  /// repair, tried where the step-aside fails), a tenth of it around other parts; 0: no joint
  /// repair. Each joint expansion tries up to
  /// 28 x 28 joint moves (more at a goal): it costs tens of single-part expansions.
  long maxJointExpansions = 50000;
  /// Expansions of one group search of three parts alone (>= 0; the file comment's group
  /// repair, tried where the joint repair of a pair fails, with three or more parts), a
  /// hundredth of it around other parts; 0: no group repair. Each group expansion tries up to 28^3
  /// joint moves, most cut at the first or second part's choice.
  long maxGroupExpansions = 100000;
  /// Random first orders tried after the first attempt (>= 0; the file comment's order
  /// samples): where it failed, until one solves; where it solved above the longest time alone,
  /// keeping the smallest makespan. 0: the first attempt only.
  int orderSamples = 8;
  /// Where the first attempt solved, samples run only while the best makespan is above this
  /// times the longest time alone (>= 1; 1: until no order is left or the budget is spent).
  double sampleAboveRatio = 1.25;
  /// Expansions of one order sample at most (> 0): a sample that needs many more than a plain
  /// attempt is in restarts and repairs, rarely the shortest plan.
  long maxExpansionsPerSample = 200000;
  /// Expansions of all the order samples together (>= 0), out of what the first attempt left
  /// of maxExpansionsTotal (which bounds the whole plan): bounds what the samples add to a
  /// plan's time.
  long maxSampleExpansions = 1000000;
  std::uint64_t orderSeed = 1;  ///< the order samples' Rng seed
  /// The single-part searches' heuristic (the joint searches always take the larger of the
  /// parts' kLattice ones).
  PlanHeuristic heuristic = PlanHeuristic::kLattice;
  double startTime = 0.0;  ///< s: the paths start here (the controller's time)
};

/// A multi-part plan: a status, and when solved one PosePath per part.
struct MultiPartPlan {
  PlanStatus status = PlanStatus::kSolved;
  int part = -1;        ///< the part the status names (-1 when solved)
  std::string message;  ///< what failed, naming the part; empty when solved
  /// One per part when solved (in the parts' order), from startTime; empty otherwise.
  std::vector<PosePath> paths;
  /// The priority order of the plan's last attempt (after its re-prioritizations), highest
  /// first: of the order sample kept when one was (bestSample), else of the first attempt.
  std::vector<int> order;
  /// Each part's time alone (planned with no other part on the array), s; NaN where not
  /// planned (a status before the searches, or a part that failed alone).
  std::vector<double> aloneTimes;
  double makespan = std::numeric_limits<double>::quiet_NaN();  ///< last arrival - startTime, s
  long expansions = 0;  ///< A* expansions, all searches and samples
  /// Exact gaps the sweeps computed (shapeDistance(), or shapeGap() at clearance 0), all
  /// searches: where the time goes.
  long shapeGaps = 0;
  int restarts = 0;      ///< re-prioritizations made (in every attempt)
  int stepAsides = 0;    ///< step-aside repairs made (in every attempt)
  int jointRepairs = 0;  ///< joint repairs made (in every attempt)
  int groupRepairs = 0;  ///< group repairs (three parts searched jointly) made (in every attempt)
  int orderSamples = 0;  ///< random first orders tried after the first (options.orderSamples)
  int bestSample = -1;   ///< the sample whose plan this is (-1: the first order's)

  bool solved() const { return status == PlanStatus::kSolved; }
  /// The longest of aloneTimes, s (NaN if any is NaN).
  double longestAloneTime() const {
    double m = 0.0;
    for (double t : aloneTimes)
      m = std::isnan(t) ? t : std::max(m, t);
    return aloneTimes.empty() ? std::numeric_limits<double>::quiet_NaN() : m;
  }
  /// makespan / longestAloneTime(): the issue's goal is <= 1.5. NaN unless solved; 1 when
  /// every part stays where it is.
  double makespanRatio() const {
    const double alone = longestAloneTime();
    if (!solved()) return std::numeric_limits<double>::quiet_NaN();
    return alone > 0.0 ? makespan / alone : 1.0;
  }
};

namespace detail {

/// A planned part seen by the parts planned after it.
struct PlanReservation {
  const PlanarShape* shape = nullptr;
  const PosePath* path = nullptr;
  /// The fastest any point of the footprint moves along the path, m/s: |v| + |omega| R.
  double pointSpeed = 0.0;
};

/// The gap from footprint @p a at @p pa to footprint @p b at @p pb, or a lower bound of it
/// when that already exceeds @p clearance; negative for an overlap. The bounds, from the
/// cheapest: the centres' distance minus both bounding radii; each outline against the
/// other's bounding circle (PlanarShape::signedDistance, O(vertices)); then shapeDistance()
/// (O(n m)), or shapeGap() at clearance 0 (where a touch is allowed and an overlap is not),
/// counted in @p exactGaps.
inline double footprintGap(const PlanarShape& a, const Pose2& pa, const PlanarShape& b,
                           const Pose2& pb, double clearance, long& exactGaps) {
  const double ra = a.boundingRadius();
  const double rb = b.boundingRadius();
  double bound = (pa.position() - pb.position()).norm() - ra - rb;
  if (bound >= clearance) return bound;
  bound = std::max(bound, -a.signedDistance(between(pa, pb).position()) - rb);
  if (bound >= clearance) return bound;
  bound = std::max(bound, -b.signedDistance(between(pb, pa).position()) - ra);
  if (bound >= clearance) return bound;
  ++exactGaps;
  // With a clearance an overlap and a touch are both conflicts: the distance is enough.
  if (clearance > 0.0) return shapeDistance(a, pa, b, pb);
  const ShapeGap g = shapeGap(a, pa, b, pb);
  return g.overlap ? -1.0 : g.distance;
}

class JointSearch;

/// One part's lattice state (a PartSearch node without its time): position steps from the
/// start, heading steps from the start's (unwrapped), or the exact goal pose (its heading the
/// goal's equivalent nearest lattice heading k).
struct LatticeState {
  int i, j, k;
  bool goal;
};

/// One move on a part's lattice: where to, and its own fewest time steps (0: staying, or onto
/// a goal it already is on).
struct LatticeMove {
  LatticeState to;
  long steps;
};

/// One part's lattice states, dense (positions over its region's box, headings up to its
/// symmetry, then its goal), and each state's time steps to the goal with no other part on the
/// array: Dijkstra from the goal over the part's own moves (which cost the same both ways),
/// PartSearch::buildDistances(). The exact cost of a relaxed problem (the other parts gone),
/// so an admissible and consistent heuristic for the part's search and, taking the larger of
/// the parts', for a joint one.
struct LatticeDistances {
  static constexpr long kUnreached = std::numeric_limits<long>::max();
  int i0 = 0, j0 = 0, ni = 0, nj = 0, period = 1;
  /// Per state; kUnreached: the goal cannot be reached from there, even alone.
  std::vector<long> toGo;
  std::size_t goal() const { return toGo.size() - 1; }
};

/// One part's space-time A* around a set of reservations.
class PartSearch {
 public:
  enum class Outcome { kFound, kBudget, kExhausted };

  /// @p distances: the part's LatticeDistances (the same start, goal, region and options), or
  /// null to build them here (a few milliseconds on the 16 x 16 array).
  PartSearch(const PlanPart& part, const MultiPartPlanOptions& o,
             const std::vector<PlanReservation>& reserved,
             const LatticeDistances* distances = nullptr)
      : part_(part), o_(o), reserved_(reserved) {
    symmetry_ = part.footprint.symmetryOrder();
    radius_ = part.footprint.boundingRadius();
    if (symmetry_ == PlanarShape::kContinuousSymmetry) {
      headingCount_ = 1;
      keyPeriod_ = 1;
      psi_ = 0.0;
    } else {
      const int perSymmetry =
          std::max(1, static_cast<int>(std::ceil(kTwoPi / symmetry_ / o.headingStep - 1e-9)));
      headingCount_ = perSymmetry * symmetry_;
      keyPeriod_ = perSymmetry;
      psi_ = kTwoPi / headingCount_;
    }
    // The heuristic's turning time from each heading (states 2 pi / n apart share one).
    turnTime_.resize(static_cast<std::size_t>(keyPeriod_));
    for (int k = 0; k < keyPeriod_; ++k)
      turnTime_[static_cast<std::size_t>(k)] =
          std::abs(symmetricHeadingError(part.goal.yaw - (part.start.yaw + k * psi_), symmetry_)) /
          o.maxAngularSpeed;
    for (const PlanReservation& r : reserved_)
      lastEnd_ = std::max(lastEnd_, r.path->endTime());
    gaps_.resize(reserved_.size());
    staticStep_ = lastEnd_ > o.startTime
                      ? static_cast<long>(std::ceil((lastEnd_ - o.startTime) / o.timeStep))
                      : 0;
    findNearGoal();
    if (distances != nullptr) {
      distances_ = distances;
    } else {
      buildDistances(own_);
      distances_ = &own_;
    }
  }
  PartSearch(const PartSearch&) = delete;  // distances_ may point into own_
  PartSearch& operator=(const PartSearch&) = delete;

  /// The part's LatticeDistances (the heuristic's table), to reuse for its later searches.
  const LatticeDistances& distances() const { return *distances_; }

  /// Runs the search with at most @p budget expansions.
  Outcome run(long budget) {
    nodes_.clear();
    open_ = {};
    closed_.clear();
    nodes_.push_back(Node{0, 0, 0, 0, -1, false});
    open_.push(Entry{heuristic(nodes_[0]), 0, 0});
    while (!open_.empty()) {
      const Entry e = open_.top();
      open_.pop();
      const Node n = nodes_[static_cast<std::size_t>(e.id)];
      const Key key = keyOf(n);
      if (closed_.count(key) != 0) continue;  // reached as early by another way
      if (expansions_ >= budget) return Outcome::kBudget;
      ++expansions_;
      // Lazy: the move into a state is swept when the state comes up, not when it is found
      // (most states found are never expanded); a state reached by a conflicting move stays
      // open for its other ways in.
      if (n.parent >= 0 && !moveFree(n, key)) continue;
      closed_.insert(key);
      if (n.goal) {
        if (sweepFree(poseOf(n), 0.0, Vec2::Zero(), n.t, std::max(n.t, staticStep_), nullptr,
                      nullptr)) {
          goalNode_ = e.id;
          return Outcome::kFound;
        }
        continue;  // an earlier part passes the goal later: arrive later
      }
      expand(e.id);
    }
    return Outcome::kExhausted;
  }

  long expansions() const { return expansions_; }
  /// shapeGap() calls the search made (the sweep's cost where parts pass close).
  long exactGaps() const { return exactGaps_; }

  /// The found path, consecutive moves of one velocity and turn rate merged (a turn per
  /// segment below pi, PosePath's limit), from startTime.
  PosePath path() const {
    std::vector<int> chain;
    for (int id = goalNode_; id >= 0; id = nodes_[static_cast<std::size_t>(id)].parent)
      chain.push_back(id);
    std::reverse(chain.begin(), chain.end());
    std::vector<Pose2> poses;
    std::vector<long> steps;
    for (int id : chain) {
      const Node& n = nodes_[static_cast<std::size_t>(id)];
      poses.push_back(poseOf(n));
      steps.push_back(n.t);
    }
    return pathThrough(poses, steps);
  }

 private:
  friend class JointSearch;

  /// The path through @p poses at time steps @p steps (non-decreasing), consecutive moves of
  /// one velocity and turn rate merged (a turn per segment below pi, PosePath's limit).
  PosePath pathThrough(const std::vector<Pose2>& poses, const std::vector<long>& stepOf) const {
    std::vector<Pose2> w;
    std::vector<long> steps;
    for (std::size_t m = 0; m < poses.size(); ++m) {
      const Pose2& p = poses[m];
      const long t = stepOf[m];
      if (!steps.empty() && t == steps.back()) continue;  // a zero-time last move: same pose
      if (w.size() >= 2) {
        const std::size_t k = w.size() - 1;
        const double dPrev = static_cast<double>(steps[k] - steps[k - 1]);
        const double dNew = static_cast<double>(t - steps[k]);
        const Vec2 vPrev = (w[k].position() - w[k - 1].position()) / dPrev;
        const Vec2 vNew = (p.position() - w[k].position()) / dNew;
        const double wPrev = (w[k].yaw - w[k - 1].yaw) / dPrev;
        const double wNew = (p.yaw - w[k].yaw) / dNew;
        const double scale = o_.positionStep;
        const bool same = (vPrev - vNew).norm() <= 1e-9 * scale && std::abs(wPrev - wNew) <= 1e-9 &&
                          std::abs(p.yaw - w[k - 1].yaw) < 3.0;
        if (same) {
          w[k] = p;
          steps[k] = t;
          continue;
        }
      }
      w.push_back(p);
      steps.push_back(t);
    }
    if (w.size() == 1) {  // never moved: hold the start for one step
      w.push_back(w.front());
      steps.push_back(1);
    }
    std::vector<double> times(steps.size());
    for (std::size_t k = 0; k < steps.size(); ++k)
      times[k] = timeOf(steps[k]);
    return PosePath(std::move(w), std::move(times));
  }

  struct Node {
    int i, j;    ///< position on the lattice, steps from the start
    int k;       ///< heading steps from the start's (unwrapped); the goal: the last node's
    long t;      ///< time steps from startTime
    int parent;  ///< -1: the root
    bool goal;   ///< the exact goal pose
  };
  struct Entry {
    double f;
    long g;
    int id;
    bool operator<(const Entry& b) const {  // priority_queue: the largest on top
      if (f != b.f) return f > b.f;
      if (g != b.g) return g < b.g;  // deeper first among equal f
      return id > b.id;
    }
  };
  struct Key {
    int i, j, k;
    long t;
    bool operator==(const Key& b) const { return i == b.i && j == b.j && k == b.k && t == b.t; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = 1469598103934665603ULL;
      for (std::uint64_t v : {static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.i)),
                              static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.j)),
                              static_cast<std::uint64_t>(static_cast<std::uint32_t>(key.k)),
                              static_cast<std::uint64_t>(key.t)})
        h = (h ^ v) * 1099511628211ULL;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };

  Key keyOf(const Node& n) const {
    const long t = std::min(n.t, staticStep_);
    if (n.goal) return Key{std::numeric_limits<int>::min(), 0, 0, t};
    const int k = ((n.k % keyPeriod_) + keyPeriod_) % keyPeriod_;
    return Key{n.i, n.j, k, t};
  }

  double timeOf(long step) const { return o_.startTime + static_cast<double>(step) * o_.timeStep; }

  Pose2 latticePose(int i, int j, int k) const {
    return Pose2(part_.start.x + i * o_.positionStep, part_.start.y + j * o_.positionStep,
                 part_.start.yaw + k * psi_);
  }
  /// The exact goal with the equivalent heading nearest @p yaw.
  Pose2 goalFrom(double yaw) const {
    return Pose2(part_.goal.position(),
                 yaw + symmetricHeadingError(part_.goal.yaw - yaw, symmetry_));
  }
  Pose2 poseOf(const Node& n) const {
    const Pose2 p = latticePose(n.i, n.j, n.k);
    return n.goal ? goalFrom(p.yaw) : p;
  }

  /// A lower bound of the time steps from @p n to the goal (MultiPartPlanOptions::heuristic);
  /// LatticeDistances::kUnreached where the part cannot reach its goal from there even alone.
  double heuristic(const Node& n) const {
    if (n.goal) return 0.0;
    if (o_.heuristic == PlanHeuristic::kLattice)
      return static_cast<double>(distances_->toGo[indexOf(LatticeState{n.i, n.j, n.k, false})]);
    if (o_.heuristic == PlanHeuristic::kNone) return 0.0;
    const Pose2 p = poseOf(n);
    const double d = (p.position() - part_.goal.position()).norm() / o_.maxLinearSpeed;
    const int k = ((n.k % keyPeriod_) + keyPeriod_) % keyPeriod_;
    return std::max(d, turnTime_[static_cast<std::size_t>(k)]) / o_.timeStep;
  }

  /// The fewest time steps (>= 1) of a move of @p distance (m) and @p turn (rad).
  long stepsFor(double distance, double turn) const {
    const double t = std::max(distance / o_.maxLinearSpeed, std::abs(turn) / o_.maxAngularSpeed);
    long steps = std::max(1L, static_cast<long>(std::ceil(t / o_.timeStep)));
    // ceil of a quotient rounded up by one ulp is one step too many: keep the fewest whose
    // duration still covers t (so the caps hold exactly, not within rounding).
    if (steps > 1 && static_cast<double>(steps - 1) * o_.timeStep >= t) --steps;
    return steps;
  }

  /// Whether the centre may be at lattice half-point (@p i2, @p j2) / 2 (nodes at even
  /// coordinates, move midpoints between), cached.
  bool inRegion(int i2, int j2) {
    const Key key{i2, j2, 0, 0};
    const auto it = region_.find(key);
    if (it != region_.end()) return it->second;
    const Vec2 p = part_.start.position() + 0.5 * o_.positionStep * Vec2(i2, j2);
    const bool inside = part_.region.contains(p);
    region_.emplace(key, inside);
    return inside;
  }

  /// The gap from the footprint at @p pose to reservation @p r at time @p t (footprintGap()).
  double gapTo(const Pose2& pose, const PlanReservation& r, double t) const {
    return footprintGap(part_.footprint, pose, *r.shape, r.path->pose(t), o_.clearance, exactGaps_);
  }

  /// gapTo() at a lattice state (@p key: a node at its time step), cached per reservation:
  /// every move out of a node starts with the same sample.
  double cachedGap(std::size_t r, const Key& key, const Pose2& pose, double t) const {
    auto& cache = gaps_[r];
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    const double g = gapTo(pose, reserved_[r], t);
    cache.emplace(key, g);
    return g;
  }

  /// Whether the part moving from @p a at time step @p step0 to a + (@p dp, @p turn) at
  /// @p step1, linearly, keeps the clearance from every reservation (the file comment's
  /// sweep). @p from and @p to: the lattice states at the two ends (cached gaps), or null.
  bool sweepFree(const Pose2& a, double turn, const Vec2& dp, long step0, long step1,
                 const Key* from, const Key* to) const {
    const double c = o_.clearance;
    const double t0 = timeOf(step0), t1 = timeOf(step1);
    const double duration = t1 - t0;
    // This move's own bound of its points' speed: |v| + |omega| R.
    const double own = duration > 0.0 ? (dp.norm() + std::abs(turn) * radius_) / duration : 0.0;
    for (std::size_t ri = 0; ri < reserved_.size(); ++ri) {
      const PlanReservation& r = reserved_[ri];
      auto poseAt = [&](double t) {
        const double s = duration > 0.0 ? (t - t0) / duration : 0.0;
        return Pose2(a.position() + s * dp, a.yaw + s * turn);
      };
      auto gapAt = [&](double t, const Key* key) {
        return key ? cachedGap(ri, *key, poseAt(t), t) : gapTo(poseAt(t), r, t);
      };
      const double g0 = gapAt(t0, from);
      if (g0 < c) return false;
      if (duration <= 0.0) continue;
      const double g1 = gapAt(t1, to);
      if (g1 < c) return false;
      if (!intervalFree(t0, g0, t1, g1, own, r.pointSpeed, r.path->endTime(), gapAt)) return false;
    }
    return true;
  }

  /// Whether the gap stays >= clearance - sweptTolerance between samples @p ga at @p ta and
  /// @p gb at @p tb (both >= clearance): it changes at most at V = @p own + @p moving (the
  /// latter until the reservation's @p end), so it is at least (ga + gb - V (tb - ta)) / 2 in
  /// between; where that is not enough, the midpoint is sampled and both halves checked, down
  /// to halves V (tb - ta) <= 2 sweptTolerance long.
  template <typename GapAt>
  bool intervalFree(double ta, double ga, double tb, double gb, double own, double moving,
                    double end, GapAt& gapAt) const {
    const double c = o_.clearance;
    const double v = own + (ta < end ? moving : 0.0);
    if (ga + gb - v * (tb - ta) >= 2.0 * c) return true;
    if (v * (tb - ta) <= 2.0 * o_.sweptTolerance) return true;
    const double tm = 0.5 * (ta + tb);
    const double gm = gapAt(tm, nullptr);
    if (gm < c) return false;
    return intervalFree(ta, ga, tm, gm, own, moving, end, gapAt) &&
           intervalFree(tm, gm, tb, gb, own, moving, end, gapAt);
  }

  void push(const Node& n) {
    if (closed_.count(keyOf(n)) != 0) return;
    const double h = heuristic(n);
    if (h >= static_cast<double>(LatticeDistances::kUnreached)) return;  // no way home, even alone
    nodes_.push_back(n);
    const int id = static_cast<int>(nodes_.size()) - 1;
    open_.push(Entry{static_cast<double>(n.t) + h, n.t, id});
  }

  /// Whether the move from @p n's parent into @p n (state @p key) keeps the clearance.
  bool moveFree(const Node& n, const Key& key) const {
    const Node& from = nodes_[static_cast<std::size_t>(n.parent)];
    const Pose2 a = poseOf(from);
    const Pose2 b = poseOf(n);
    const double turn = n.goal ? b.yaw - a.yaw : (n.k - from.k) * psi_;
    const Key fromKey = keyOf(from);
    return sweepFree(a, turn, b.position() - a.position(), from.t, n.t, &fromKey, &key);
  }

  void expand(int id) {
    const Node n = nodes_[static_cast<std::size_t>(id)];
    const Pose2 here = poseOf(n);
    // Wait: only until the world is static (later, waiting changes nothing).
    if (n.t < staticStep_) push(Node{n.i, n.j, n.k, n.t + 1, id, false});
    forEachLatticeStep(n.i, n.j, [&](int di, int dj, int dk, long steps) {
      push(Node{n.i + di, n.j + dj, n.k + dk, n.t + steps, id, false});
    });
    // The last move, to the exact goal.
    const long toGoal = goalMoveSteps(here);
    if (toGoal >= 0) push(Node{n.i, n.j, n.k, n.t + toGoal, id, true});
  }

  /// Calls @p f(di, dj, dk, steps) for every lattice move from cell (i, j), at any heading
  /// index, that stays in the region (its end and its midpoint), in the order the search
  /// pushes them.
  template <typename F>
  void forEachLatticeStep(int i, int j, F&& f) {
    const int turns = headingCount_ > 1 ? 1 : 0;
    for (int dk = -turns; dk <= turns; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          if (!inRegion(2 * (i + di), 2 * (j + dj)) || !inRegion(2 * i + di, 2 * j + dj)) continue;
          const double distance = o_.positionStep * std::hypot(di, dj);
          f(di, dj, dk, stepsFor(distance, dk * psi_));
        }
  }

  /// The time steps of the last move from the lattice pose @p here to the exact goal, or -1
  /// where there is none (the goal more than two steps away in x or y, or a heading step, or
  /// the move's midpoint outside the region); 0 when @p here is the goal.
  long goalMoveSteps(const Pose2& here) const {
    const Vec2 toGoal = part_.goal.position() - here.position();
    const double headingError = symmetricHeadingError(part_.goal.yaw - here.yaw, symmetry_);
    const double near = 2.0 * o_.positionStep * (1.0 + 1e-9);
    if (std::abs(toGoal.x()) > near || std::abs(toGoal.y()) > near ||
        std::abs(headingError) > psi_ * (1.0 + 1e-9) ||
        !part_.region.contains(here.position() + 0.5 * toGoal))
      return -1;
    const bool there = toGoal.squaredNorm() == 0.0 && headingError == 0.0;
    return there ? 0 : stepsFor(toGoal.norm(), headingError);
  }

  /// State @p s's index in the part's LatticeDistances (every state the search makes lies in
  /// its region, so in the box).
  std::size_t indexOf(const LatticeState& s) const {
    const LatticeDistances& l = *distances_;
    if (s.goal) return l.goal();
    const int k = ((s.k % l.period) + l.period) % l.period;
    const auto cell = static_cast<std::size_t>(s.j - l.j0) * static_cast<std::size_t>(l.ni) +
                      static_cast<std::size_t>(s.i - l.i0);
    return cell * static_cast<std::size_t>(l.period) + static_cast<std::size_t>(k);
  }

  /// The lattice positions within two steps of the goal in x and in y (the last move,
  /// backwards: where the part leaves its goal for), in its region.
  void findNearGoal() {
    const double h = o_.positionStep;
    const Vec2 d = part_.goal.position() - part_.start.position();
    const int ci = static_cast<int>(std::lround(d.x() / h));
    const int cj = static_cast<int>(std::lround(d.y() / h));
    const double near = 2.0 * h * (1.0 + 1e-9);
    for (int j = cj - 3; j <= cj + 3; ++j)
      for (int i = ci - 3; i <= ci + 3; ++i) {
        const Pose2 p = latticePose(i, j, 0);
        const Vec2 toGoal = part_.goal.position() - p.position();
        if (std::abs(toGoal.x()) <= near && std::abs(toGoal.y()) <= near &&
            inRegion(2 * i, 2 * j) && part_.region.contains(p.position() + 0.5 * toGoal))
          nearGoal_.emplace_back(i, j);
      }
  }

  /// The part's moves out of @p s (the first: staying), as expand() makes them, and off the
  /// goal the goal move backwards.
  void movesOf(const LatticeState& s, std::vector<LatticeMove>& out) {
    out.clear();
    out.push_back(LatticeMove{s, 0});
    if (!s.goal) {
      forEachLatticeStep(s.i, s.j, [&](int di, int dj, int dk, long steps) {
        out.push_back(LatticeMove{LatticeState{s.i + di, s.j + dj, s.k + dk, false}, steps});
      });
      const long toGoal = goalMoveSteps(latticePose(s.i, s.j, s.k));
      if (toGoal >= 0) out.push_back(LatticeMove{LatticeState{s.i, s.j, s.k, true}, toGoal});
      return;
    }
    // Off the goal: to a lattice state it could have come from (the goal move backwards).
    const Pose2 at = poseOf(Node{s.i, s.j, s.k, 0, -1, true});
    const int reach = headingCount_ > 1 ? 2 : 0;
    for (const auto& ij : nearGoal_)
      for (int k = s.k - reach; k <= s.k + reach; ++k) {
        const Pose2 p = latticePose(ij.first, ij.second, k);
        const double turn = p.yaw - at.yaw;
        if (std::abs(turn) > psi_ * (1.0 + 1e-9)) continue;
        const double distance = (p.position() - at.position()).norm();
        if (distance == 0.0 && turn == 0.0) continue;  // the goal itself: a state apart
        out.push_back(
            LatticeMove{LatticeState{ij.first, ij.second, k, false}, stepsFor(distance, turn)});
      }
  }

  /// The part's LatticeDistances into @p l: the box, and Dijkstra's time steps to the goal
  /// from every state over its own moves (which go both ways at the same cost: from the goal
  /// outwards).
  void buildDistances(LatticeDistances& l) {
    const double h = o_.positionStep;
    const Box2& box = part_.region.box();
    const Vec2 start = part_.start.position();
    l.i0 = static_cast<int>(std::floor((box.min().x() - start.x()) / h)) - 1;
    l.j0 = static_cast<int>(std::floor((box.min().y() - start.y()) / h)) - 1;
    l.ni = static_cast<int>(std::ceil((box.max().x() - start.x()) / h)) + 2 - l.i0;
    l.nj = static_cast<int>(std::ceil((box.max().y() - start.y()) / h)) + 2 - l.j0;
    l.period = keyPeriod_;
    l.toGo.assign(static_cast<std::size_t>(l.ni) * static_cast<std::size_t>(l.nj) *
                          static_cast<std::size_t>(l.period) +
                      1,
                  LatticeDistances::kUnreached);
    distances_ = &l;  // indexOf() below reads the box from it
    // The goal entered from the lattice heading nearest the goal's: its moves off are to
    // every state the goal move comes from.
    const int kGoal =
        psi_ > 0.0 ? static_cast<int>(std::lround((part_.goal.yaw - part_.start.yaw) / psi_)) : 0;
    using Item = std::pair<long, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    l.toGo[l.goal()] = 0;
    open.emplace(0, l.goal());
    std::vector<LatticeMove> moves;
    while (!open.empty()) {
      const Item top = open.top();
      open.pop();
      if (top.first > l.toGo[top.second]) continue;
      LatticeState s{0, 0, kGoal, true};
      if (top.second != l.goal()) {
        const auto per = static_cast<std::size_t>(l.period);
        const std::size_t cell = top.second / per;
        s = LatticeState{l.i0 + static_cast<int>(cell % static_cast<std::size_t>(l.ni)),
                         l.j0 + static_cast<int>(cell / static_cast<std::size_t>(l.ni)),
                         static_cast<int>(top.second % per), false};
      }
      movesOf(s, moves);
      for (std::size_t m = 1; m < moves.size(); ++m) {
        const std::size_t next = indexOf(moves[m].to);
        const long cost = top.first + moves[m].steps;
        if (cost < l.toGo[next]) {
          l.toGo[next] = cost;
          open.emplace(cost, next);
        }
      }
    }
  }

  const PlanPart& part_;
  const MultiPartPlanOptions& o_;
  const std::vector<PlanReservation>& reserved_;
  int symmetry_ = 1;
  double radius_ = 0.0;
  int headingCount_ = 1;  ///< heading steps in a full turn
  int keyPeriod_ = 1;     ///< heading steps in 2 pi / symmetry
  double psi_ = 0.0;
  std::vector<double> turnTime_;  ///< |heading error| / maxAngularSpeed per heading key, s
  double lastEnd_ = -std::numeric_limits<double>::infinity();  ///< last reservation's end, s
  long staticStep_ = 0;  ///< from this time step on the world is static
  std::vector<Node> nodes_;
  std::priority_queue<Entry> open_;
  std::unordered_set<Key, KeyHash> closed_;  ///< states expanded (reached at their earliest)
  std::unordered_map<Key, bool, KeyHash> region_;
  /// gapTo() at lattice states, one map per reservation.
  mutable std::vector<std::unordered_map<Key, double, KeyHash>> gaps_;
  mutable long exactGaps_ = 0;  ///< shapeGap() calls
  long expansions_ = 0;
  int goalNode_ = -1;
  std::vector<std::pair<int, int>> nearGoal_;  ///< findNearGoal()
  LatticeDistances own_;                       ///< built here when none was given
  const LatticeDistances* distances_ = nullptr;
};

/// The joint repairs (the file comment): a group of two or three parts' space-time A* over their
/// joint lattice state, around a set of reservations of the other parts. A joint move is one
/// move of each part (one of its lattice moves, the move onto or off its exact goal, or
/// staying), all lasting the longest one's time steps (the shorter stretched: slower, within
/// the caps); all staying is a wait of one time step, only until the world is static. Cost:
/// time until every part rests at its goal; heuristic: the largest of the parts' own (a lower
/// bound of the group's: each part's own is, and a joint move lasts at least each part's move),
/// so consistent. A joint move is enumerated part by part and cut as soon as a part's new state
/// cannot reach its goal alone or comes closer than the clearance to a part already chosen
/// (the gap at a joint state is cached per pair of part states: it does not depend on time);
/// the sweeps against the reservations and between the parts come last. With no reservation the
/// world is static from the start: states are keyed without time and an exhausted search proves
/// that the group has no synchronized joint path on its lattices.
class JointSearch {
 public:
  using Outcome = PartSearch::Outcome;
  static constexpr std::size_t kMaxParts = 3;  ///< the largest group

  /// @p group: the parts (2 to kMaxParts); @p tables: their LatticeDistances, one per part (a
  /// null entry: built here).
  JointSearch(const std::vector<const PlanPart*>& group, const MultiPartPlanOptions& o,
              const std::vector<PlanReservation>& reserved,
              const std::vector<const LatticeDistances*>& tables)
      : o_(o), count_(group.size()), reserved_(!reserved.empty()) {
    DELTAARRAY_CHECK(count_ >= 2 && count_ <= kMaxParts && tables.size() == count_,
                     "JointSearch: expected 2 to " << kMaxParts
                                                   << " parts with one table each, got " << count_
                                                   << " parts and " << tables.size() << " tables");
    std::uint64_t stride = 1;
    for (std::size_t w = 0; w < count_; ++w) {
      parts_[w] = std::make_unique<PartSearch>(*group[w], o, reserved, tables[w]);
      stride_[w] = stride;
      const auto states = static_cast<std::uint64_t>(parts_[w]->distances().toGo.size());
      // The joint state in one number: the product of the parts' state counts must fit.
      DELTAARRAY_CHECK(stride <= std::numeric_limits<std::uint64_t>::max() / states,
                       "JointSearch: expected a joint lattice of at most 2^64 states, got more ("
                           << count_ << " parts)");
      stride *= states;
    }
    staticStep_ = parts_[0]->staticStep_;
  }
  /// Two parts: JointSearch({&a, &b}, o, reserved, {da, db}).
  JointSearch(const PlanPart& a, const PlanPart& b, const MultiPartPlanOptions& o,
              const std::vector<PlanReservation>& reserved, const LatticeDistances* da = nullptr,
              const LatticeDistances* db = nullptr)
      : JointSearch(std::vector<const PlanPart*>{&a, &b}, o, reserved,
                    std::vector<const LatticeDistances*>{da, db}) {}

  /// Runs the search with at most @p budget expansions and @p maxNodes joint states stored (a
  /// group's far-apart parts pass nearly all 28^3 joint moves: the states found, not the
  /// expansions, bound its time and memory there).
  Outcome run(long budget, std::size_t maxNodes = std::numeric_limits<std::size_t>::max()) {
    nodes_.clear();
    open_ = {};
    seen_.clear();
    Node root{};
    root.t = 0;
    root.parent = -1;
    for (std::size_t w = 0; w < count_; ++w)
      root.s[w] = PartState{0, 0, 0, false};
    nodes_.push_back(root);
    seen_.emplace(keyOf(root), Seen{0, false});
    open_.push(Entry{heuristic(root), 0, 0});
    while (!open_.empty()) {
      const Entry e = open_.top();
      open_.pop();
      const Node n = nodes_[static_cast<std::size_t>(e.id)];
      Seen& seen = seen_[keyOf(n)];
      if (seen.closed) continue;  // reached as early by another way
      if (expansions_ >= budget || nodes_.size() >= maxNodes) return Outcome::kBudget;
      ++expansions_;
      seen.closed = true;
      if (atGoals(n)) {
        goalNode_ = e.id;
        return Outcome::kFound;
      }
      expand(e.id);
    }
    return Outcome::kExhausted;
  }

  long expansions() const { return expansions_; }
  long exactGaps() const {
    long g = exactGaps_;
    for (std::size_t w = 0; w < count_; ++w)
      g += parts_[w]->exactGaps();
    return g;
  }
  /// Joint states stored (every one found; 64 bytes each, with the hash maps' entries the
  /// search's memory).
  std::size_t nodes() const { return nodes_.size(); }

  /// Part @p which's (its index in the group) path of the found joint path, from startTime; a
  /// part that arrives early ends there (it rests at its goal while the others go on).
  PosePath path(std::size_t which) const {
    std::vector<int> chain;
    for (int id = goalNode_; id >= 0; id = nodes_[static_cast<std::size_t>(id)].parent)
      chain.push_back(id);
    std::reverse(chain.begin(), chain.end());
    std::vector<Pose2> poses;
    std::vector<long> steps;
    for (int id : chain) {
      const Node& n = nodes_[static_cast<std::size_t>(id)];
      poses.push_back(poseOf(which, n.s[which]));
      steps.push_back(n.t);
    }
    // Resting at the goal to the end adds nothing: end at the arrival.
    while (poses.size() > 1 && samePose(poses[poses.size() - 1], poses[poses.size() - 2])) {
      poses.pop_back();
      steps.pop_back();
    }
    return part(which).pathThrough(poses, steps);
  }

 private:
  using PartState = LatticeState;
  using Move = LatticeMove;
  struct Node {
    std::array<PartState, kMaxParts> s;
    long t;
    int parent;
  };
  struct Entry {
    double f;
    long g;
    int id;
    bool operator<(const Entry& b) const {
      if (f != b.f) return f > b.f;
      if (g != b.g) return g < b.g;
      return id > b.id;
    }
  };
  /// A joint state: the parts' dense state indices (LatticeDistances) in one number (mixed
  /// radix), and the time step (capped at the static step).
  struct Key {
    std::uint64_t state;
    long t;
    bool operator==(const Key& b) const { return state == b.state && t == b.t; }
  };
  static constexpr long kUnreached = LatticeDistances::kUnreached;
  /// A state found: its earliest time step so far, and whether it was expanded.
  struct Seen {
    long t;
    bool closed;
  };
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = key.state * 0x9E3779B97F4A7C15ULL;
      h ^= static_cast<std::uint64_t>(key.t) * 0xC2B2AE3D27D4EB4FULL;
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  struct IndexHash {
    std::size_t operator()(std::uint64_t v) const {
      const std::uint64_t h = v * 0x9E3779B97F4A7C15ULL;
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  /// One part's moves out of the expanded state, with what the enumeration needs of each.
  struct Moves {
    std::vector<Move> moves;      ///< PartSearch::movesOf(): the first is staying
    std::vector<std::size_t> to;  ///< the move's end in the part's LatticeDistances
    std::vector<long> toGo;       ///< its time steps to the goal alone there
    std::vector<Pose2> pose;      ///< the pose there
    std::vector<signed char> ok;  ///< freeOfReserved() per move and stretched duration
  };

  static bool samePose(const Pose2& a, const Pose2& b) {
    return a.x == b.x && a.y == b.y && a.yaw == b.yaw;
  }

  const PartSearch& part(std::size_t which) const { return *parts_[which]; }

  static PartSearch::Node single(const PartState& s) {
    return PartSearch::Node{s.i, s.j, s.k, 0, -1, s.goal};
  }
  Pose2 poseOf(std::size_t which, const PartState& s) const {
    return part(which).poseOf(single(s));
  }

  /// Part @p which's state @p s in its LatticeDistances.
  std::size_t indexOf(std::size_t which, const PartState& s) const {
    return part(which).indexOf(s);
  }

  Key keyOf(const Node& n) const {
    std::uint64_t state = 0;
    for (std::size_t w = 0; w < count_; ++w)
      state += stride_[w] * indexOf(w, n.s[w]);
    return Key{state, std::min(n.t, staticStep_)};
  }

  /// The largest of the parts' time steps to their goals alone.
  double heuristic(const Node& n) const {
    long h = 0;
    for (std::size_t w = 0; w < count_; ++w)
      h = std::max(h, part(w).distances().toGo[indexOf(w, n.s[w])]);
    return static_cast<double>(h);
  }

  /// Whether every part is at its goal and, around reservations, may rest there for ever.
  bool atGoals(const Node& n) const {
    for (std::size_t w = 0; w < count_; ++w)
      if (!n.s[w].goal) return false;
    if (!reserved_) return true;
    const long until = std::max(n.t, staticStep_);
    for (std::size_t w = 0; w < count_; ++w)
      if (!part(w).sweepFree(poseOf(w, n.s[w]), 0.0, Vec2::Zero(), n.t, until, nullptr, nullptr))
        return false;
    return true;
  }

  /// Whether part @p which's move @p m from @p s, stretched to @p steps time steps from
  /// @p step0, keeps the clearance from the reservations (PartSearch's sweep, its caches).
  bool freeOfReserved(std::size_t which, const PartState& s, const Move& m, long step0,
                      long steps) const {
    const PartSearch& ps = part(which);
    const Pose2 a = poseOf(which, s);
    const Pose2 b = poseOf(which, m.to);
    const PartSearch::Key from = ps.keyOf(PartSearch::Node{s.i, s.j, s.k, step0, -1, s.goal});
    const PartSearch::Key to =
        ps.keyOf(PartSearch::Node{m.to.i, m.to.j, m.to.k, step0 + steps, -1, m.to.goal});
    return ps.sweepFree(a, b.yaw - a.yaw, b.position() - a.position(), step0, step0 + steps, &from,
                        &to);
  }

  /// The pair (@p x < @p y) of the group as an index: (0, 1), (0, 2), (1, 2).
  static std::size_t pairOf(std::size_t x, std::size_t y) { return x + y - 1; }

  /// The gap between parts @p x < @p y at their states of indices @p ix, @p iy and poses
  /// @p px, @p py (footprintGap()), cached per pair of states: it does not depend on time.
  double pairGap(std::size_t x, std::size_t y, std::size_t ix, std::size_t iy, const Pose2& px,
                 const Pose2& py) {
    auto& cache = pairGaps_[pairOf(x, y)];
    const std::uint64_t key = static_cast<std::uint64_t>(ix) * part(y).distances().toGo.size() + iy;
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    const double g = footprintGap(part(x).part_.footprint, px, part(y).part_.footprint, py,
                                  o_.clearance, exactGaps_);
    cache.emplace(key, g);
    return g;
  }

  /// Whether parts @p x and @p y, moving linearly from @p a0, @p b0 to @p a1, @p b1 over time
  /// steps @p step0 to @p step1 (gaps @p g0, @p g1 at the ends, both >= clearance), keep the
  /// clearance from each other (the file comment's sweep, at the points' relative speed).
  bool mutuallyFree(std::size_t x, std::size_t y, const Pose2& a0, const Pose2& a1, const Pose2& b0,
                    const Pose2& b1, double g0, double g1, long step0, long step1) const {
    const double c = o_.clearance;
    const PartSearch& pa = part(x);
    const PartSearch& pb = part(y);
    if (step1 == step0) return true;
    const double t0 = pa.timeOf(step0), t1 = pa.timeOf(step1);
    const double duration = t1 - t0;
    const Vec2 da = a1.position() - a0.position();
    const Vec2 db = b1.position() - b0.position();
    const double ta = a1.yaw - a0.yaw, tb = b1.yaw - b0.yaw;
    // The points' relative speed: |v_a - v_b| + |omega_a| R_a + |omega_b| R_b (side by side,
    // the same way, the gap hardly changes).
    const double speed =
        ((da - db).norm() + std::abs(ta) * pa.radius_ + std::abs(tb) * pb.radius_) / duration;
    auto gapAt = [&](double t, const PartSearch::Key*) {
      const double s = (t - t0) / duration;
      return footprintGap(pa.part_.footprint, Pose2(a0.position() + s * da, a0.yaw + s * ta),
                          pb.part_.footprint, Pose2(b0.position() + s * db, b0.yaw + s * tb), c,
                          exactGaps_);
    };
    return pa.intervalFree(t0, g0, t1, g1, speed, 0.0, t1, gapAt);
  }

  void expand(int id) {
    const Node n = nodes_[static_cast<std::size_t>(id)];
    long longest = 1;
    for (std::size_t w = 0; w < count_; ++w) {
      Moves& ms = moves_[w];
      parts_[w]->movesOf(n.s[w], ms.moves);
      const std::size_t count = ms.moves.size();
      ms.to.resize(count);
      ms.toGo.resize(count);
      ms.pose.resize(count);
      const LatticeDistances& table = part(w).distances();
      for (std::size_t m = 0; m < count; ++m) {
        ms.to[m] = indexOf(w, ms.moves[m].to);
        ms.toGo[m] = table.toGo[ms.to[m]];
        ms.pose[m] = poseOf(w, ms.moves[m].to);
        longest = std::max(longest, ms.moves[m].steps);
      }
    }
    width_ = static_cast<std::size_t>(longest + 1);
    for (std::size_t w = 0; w < count_; ++w) {
      moves_[w].ok.assign(moves_[w].moves.size() * width_, -1);
      // moves_[w]'s first move is staying: its pose and index are the expanded state's
      from_[w] = moves_[w].pose[0];
    }
    for (std::size_t y = 1; y < count_; ++y)
      for (std::size_t x = 0; x < y; ++x) {
        const std::size_t pair = pairOf(x, y);
        g0_[pair] =
            pairGap(x, y, moves_[x].to[0], moves_[y].to[0], moves_[x].pose[0], moves_[y].pose[0]);
        // Dense per expansion (NaN: not looked up yet): a three-part enumeration asks each
        // pair of moves many times, the hash map once.
        moveGaps_[pair].assign(moves_[x].moves.size() * moves_[y].moves.size(),
                               std::numeric_limits<double>::quiet_NaN());
      }
    choose(n, id, 0);
  }

  /// Part @p w's move of the joint move being enumerated, then the later parts' (choice_).
  void choose(const Node& n, int id, std::size_t w) {
    const Moves& ms = moves_[w];
    for (std::size_t m = 0; m < ms.moves.size(); ++m) {
      if (ms.toGo[m] >= kUnreached) continue;  // a part that cannot get home
      bool clear = true;
      for (std::size_t x = 0; x < w && clear; ++x) {
        const std::size_t mx = choice_[x];
        const std::size_t pair = pairOf(x, w);
        double& g = moveGaps_[pair][mx * ms.moves.size() + m];
        if (std::isnan(g))
          g = pairGap(x, w, moves_[x].to[mx], ms.to[m], moves_[x].pose[mx], ms.pose[m]);
        g1_[pair] = g;
        clear = g >= o_.clearance;
      }
      if (!clear) continue;
      choice_[w] = m;
      if (w + 1 < count_)
        choose(n, id, w + 1);
      else
        finish(n, id);
    }
  }

  /// The joint move choice_ out of node @p id (@p n): pushed if it is new or earlier, and every
  /// part's move keeps the clearance from the reservations and from the others.
  void finish(const Node& n, int id) {
    long steps = 0;
    bool stay = true;
    long h = 0;
    Node m{};
    for (std::size_t w = 0; w < count_; ++w) {
      const std::size_t c = choice_[w];
      steps = std::max(steps, moves_[w].moves[c].steps);
      stay = stay && c == 0;
      h = std::max(h, moves_[w].toGo[c]);
      m.s[w] = moves_[w].moves[c].to;
    }
    if (stay) {  // all stay: a wait, until the world is static
      if (n.t >= staticStep_) return;
      steps = 1;
    }
    m.t = n.t + steps;
    m.parent = id;
    const Key key = keyOf(m);
    const auto known = seen_.find(key);
    if (known != seen_.end() && (known->second.closed || known->second.t <= m.t)) return;
    if (reserved_)
      for (std::size_t w = 0; w < count_; ++w) {
        Moves& ms = moves_[w];
        signed char& ok = ms.ok[choice_[w] * width_ + static_cast<std::size_t>(steps)];
        if (ok < 0) ok = freeOfReserved(w, n.s[w], ms.moves[choice_[w]], n.t, steps) ? 1 : 0;
        if (ok == 0) return;
      }
    for (std::size_t y = 1; y < count_; ++y)
      for (std::size_t x = 0; x < y; ++x) {
        const std::size_t pair = pairOf(x, y);
        if (!mutuallyFree(x, y, from_[x], moves_[x].pose[choice_[x]], from_[y],
                          moves_[y].pose[choice_[y]], g0_[pair], g1_[pair], n.t, m.t))
          return;
      }
    if (known != seen_.end())
      known->second.t = m.t;
    else
      seen_.emplace(key, Seen{m.t, false});
    nodes_.push_back(m);
    const int next = static_cast<int>(nodes_.size()) - 1;
    open_.push(Entry{static_cast<double>(m.t) + static_cast<double>(h), m.t, next});
  }

  static constexpr std::size_t kPairs = kMaxParts * (kMaxParts - 1) / 2;
  const MultiPartPlanOptions& o_;
  std::size_t count_ = 0;  ///< parts in the group
  /// Each part's lattice, caches and sweep against the reservations.
  std::array<std::unique_ptr<PartSearch>, kMaxParts> parts_;
  std::array<std::uint64_t, kMaxParts> stride_{};  ///< keyOf()'s mixed radix
  bool reserved_ = false;  ///< any reservation at all (none: the group alone, a static world)
  long staticStep_ = 0;
  // Per expansion, reused (no allocation once they have grown).
  std::array<Moves, kMaxParts> moves_;
  std::array<Pose2, kMaxParts> from_;
  std::array<std::size_t, kMaxParts> choice_{};
  std::array<double, kPairs> g0_{}, g1_{};  ///< pair gaps at the expanded and the new state
  std::array<std::vector<double>, kPairs> moveGaps_;  ///< pair gaps per pair of moves
  std::size_t width_ = 1;                             ///< Moves::ok's stride: the longest move + 1
  std::vector<Node> nodes_;
  std::priority_queue<Entry> open_;
  std::unordered_map<Key, Seen, KeyHash> seen_;
  /// pairGap() per pair of part states, one map per pair of the group.
  std::array<std::unordered_map<std::uint64_t, double, IndexHash>, kPairs> pairGaps_;
  mutable long exactGaps_ = 0;
  long expansions_ = 0;
  int goalNode_ = -1;
};

/// Whether footprints @p a at @p pa and @p b at @p pb keep @p clearance (and do not overlap).
inline bool keepsClearance(const PlanarShape& a, const Pose2& pa, const PlanarShape& b,
                           const Pose2& pb, double clearance) {
  const ShapeGap g = shapeGap(a, pa, b, pb);
  return !g.overlap && g.distance >= clearance;
}

/// Whether the part of @p shape moving along @p path comes closer than @p clearance to
/// @p shapeB resting at @p pose, sampled every half time step (an estimate for the order, not
/// a check of the plan).
inline bool passesBy(const PlanarShape& shape, const PosePath& path, const PlanarShape& shapeB,
                     const Pose2& pose, const MultiPartPlanOptions& o) {
  for (double t = path.startTime();; t += 0.5 * o.timeStep) {
    const double at = std::min(t, path.endTime());
    if (!keepsClearance(shape, path.pose(at), shapeB, pose, o.clearance)) return true;
    if (at >= path.endTime()) return false;
  }
}

/// PlanOrder::kDependencies: from the paths alone, part j goes before part i when i's path
/// alone passes j's start (j leaves first, i plans around it) and after it when that path
/// passes j's goal (i passes before j parks); a pair with both, or a cycle, keeps the order
/// of @p byLength (longest time alone first), which also orders the parts free to go.
inline std::vector<int> dependencyOrder(const std::vector<PlanPart>& parts,
                                        const std::vector<PosePath>& alone,
                                        const std::vector<int>& byLength,
                                        const MultiPartPlanOptions& o) {
  const std::size_t n = parts.size();
  std::vector<std::vector<char>> before(n, std::vector<char>(n, 0));  // before[a][b]: a first
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const bool start =
          passesBy(parts[i].footprint, alone[i], parts[j].footprint, parts[j].start, o);
      const bool goal =
          passesBy(parts[i].footprint, alone[i], parts[j].footprint, parts[j].goal, o);
      if (start && !goal) before[j][i] = 1;
      if (goal && !start) before[i][j] = 1;
    }
  std::vector<int> order;
  std::vector<char> placed(n, 0);
  while (order.size() < n) {
    int pick = -1;
    for (int k : byLength) {  // the first unplaced part with no unplaced part before it
      const auto kk = static_cast<std::size_t>(k);
      if (placed[kk]) continue;
      bool free = true;
      for (std::size_t a = 0; a < n && free; ++a)
        free = placed[a] || !before[a][kk];
      if (free) {
        pick = k;
        break;
      }
    }
    if (pick < 0)  // a cycle: the longest unplaced part goes first
      for (int k : byLength)
        if (!placed[static_cast<std::size_t>(k)]) {
          pick = k;
          break;
        }
    placed[static_cast<std::size_t>(pick)] = 1;
    order.push_back(pick);
  }
  return order;
}

/// The fastest any point of @p shape moves along @p path, m/s: |v| + |omega| R.
inline double pointSpeedOf(const PlanarShape& shape, const PosePath& path) {
  return path.maxLinearSpeed() + path.maxAngularSpeed() * shape.boundingRadius();
}

/// Whether footprints @p a along @p pa and @p b along @p pb (each resting at its end pose
/// after its end) keep the clearance at every instant, within options.sweptTolerance: the
/// file comment's sweep, between two whole paths (samples every time step, bisected where
/// the gap's rate bound does not settle an interval). A "true" is a guarantee (every gap >=
/// clearance - sweptTolerance), a "false" a sample closer than the clearance.
inline bool pathsKeepClearance(const PlanarShape& a, const PosePath& pa, const PlanarShape& b,
                               const PosePath& pb, const MultiPartPlanOptions& o, long& exactGaps) {
  const double c = o.clearance;
  const double va = pointSpeedOf(a, pa);
  const double vb = pointSpeedOf(b, pb);
  const double endA = pa.endTime();
  const double endB = pb.endTime();
  auto gapAt = [&](double t) { return footprintGap(a, pa.pose(t), b, pb.pose(t), c, exactGaps); };
  // Iterative bisection (an explicit stack: no recursion depth to think about).
  struct Interval {
    double ta, ga, tb, gb;
  };
  std::vector<Interval> stack;
  auto intervalFree = [&](double ta0, double ga0, double tb0, double gb0) {
    stack.assign(1, Interval{ta0, ga0, tb0, gb0});
    while (!stack.empty()) {
      const Interval iv = stack.back();
      stack.pop_back();
      const double v = (iv.ta < endA ? va : 0.0) + (iv.ta < endB ? vb : 0.0);
      if (iv.ga + iv.gb - v * (iv.tb - iv.ta) >= 2.0 * c) continue;
      if (v * (iv.tb - iv.ta) <= 2.0 * o.sweptTolerance) continue;
      const double tm = 0.5 * (iv.ta + iv.tb);
      const double gm = gapAt(tm);
      if (gm < c) return false;
      stack.push_back(Interval{tm, gm, iv.tb, iv.gb});
      stack.push_back(Interval{iv.ta, iv.ga, tm, gm});
    }
    return true;
  };
  const double t0 = std::max(pa.startTime(), pb.startTime());
  const double t1 = std::max(endA, endB);
  double ta = t0;
  double ga = gapAt(ta);
  if (ga < c) return false;
  for (long step = 1; ta < t1; ++step) {
    const double tb = std::min(t1, t0 + static_cast<double>(step) * o.timeStep);
    const double gb = gapAt(tb);
    if (gb < c || !intervalFree(ta, ga, tb, gb)) return false;
    ta = tb;
    ga = gb;
  }
  return true;
}

/// The step-aside repair of prioritized planning (the file comment): part order[@p p], which
/// found no path around the parts before it (@p paths, in priority order), parks out of the
/// way of an earlier part order[q] whose path its path alone (@p aloneK) crosses: to a
/// parking pose P (its lattice positions nearest its start, up to 8 steps each way, at its
/// start heading, that keep the clearance from order[q]'s start and goal; at most
/// options.maxParkings tried per blocker) planned around the parts before order[q]; then order[q]
/// and the parts between are re-planned around it parked; then it goes on from P (waiting there as
/// long as needed) around them all. On success @p paths holds the re-planned paths and the part's
/// own (both legs, one path) at the back; false leaves @p paths as it was.
inline bool stepAside(const std::vector<PlanPart>& parts, const MultiPartPlanOptions& o,
                      const std::vector<LatticeDistances>& tables, const std::vector<int>& order,
                      std::size_t p, const PosePath& aloneK, std::vector<PosePath>& paths,
                      long& left, MultiPartPlan& plan) {
  const auto k = static_cast<std::size_t>(order[p]);
  const PlanPart& part = parts[k];
  using Around = std::vector<std::pair<std::size_t, const PosePath*>>;
  // table: which's LatticeDistances, or null (a start or goal of its own: built there)
  auto search = [&](const PlanPart& which, const LatticeDistances* table,
                    const MultiPartPlanOptions& oo, const Around& around, PosePath& out) {
    if (left <= 0) return false;
    std::vector<PlanReservation> reserved;
    for (const auto& a : around)
      reserved.push_back(PlanReservation{&parts[a.first].footprint, a.second,
                                         pointSpeedOf(parts[a.first].footprint, *a.second)});
    PartSearch s(which, oo, reserved, table);
    const auto outcome = s.run(std::min(o.maxExpansionsPerPart, left));
    left -= s.expansions();
    plan.expansions += s.expansions();
    plan.shapeGaps += s.exactGaps();
    if (outcome != PartSearch::Outcome::kFound) return false;
    out = s.path();
    return true;
  };
  const int reach = 8;  // parking positions within 8 lattice steps of the start, each way
  for (std::size_t q = 0; q < p; ++q) {
    const auto j = static_cast<std::size_t>(order[q]);
    long gaps = 0;
    if (pathsKeepClearance(part.footprint, aloneK, parts[j].footprint, paths[q], o, gaps)) continue;
    // Parking poses, nearest first (ties: the loop's order).
    std::vector<std::pair<int, Pose2>> candidates;
    for (int dj = -reach; dj <= reach; ++dj)
      for (int di = -reach; di <= reach; ++di) {
        if (di == 0 && dj == 0) continue;
        const Pose2 park(part.start.x + di * o.positionStep, part.start.y + dj * o.positionStep,
                         part.start.yaw);
        if (!part.region.contains(park.position())) continue;
        candidates.emplace_back(di * di + dj * dj, park);
      }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    int tried = 0;
    for (const auto& candidate : candidates) {
      if (tried >= o.maxParkings || left <= 0) break;
      const Pose2& park = candidate.second;
      // Clear of the blocker's start and goal (where it rests); its way it re-plans round P
      // (measured: asking P clear of its whole current path solved fewer, 6 against 8 of 20
      // two-part tasks on the 8x8 array).
      if (!keepsClearance(parts[j].footprint, parts[j].start, part.footprint, park, o.clearance) ||
          !keepsClearance(parts[j].footprint, parts[j].goal, part.footprint, park, o.clearance))
        continue;
      ++tried;
      Around base;
      for (std::size_t r = 0; r < q; ++r)
        base.emplace_back(static_cast<std::size_t>(order[r]), &paths[r]);
      PosePath toPark = aloneK;
      if (!search(PlanPart{part.footprint, part.start, park, part.region}, nullptr, o, base,
                  toPark))
        continue;
      std::vector<PosePath> again;  // order[q .. p - 1], re-planned around the parked part
      again.reserve(p - q);
      Around around = base;
      around.emplace_back(k, &toPark);
      bool ok = true;
      for (std::size_t r = q; r < p && ok; ++r) {
        const auto m = static_cast<std::size_t>(order[r]);
        PosePath path = paths[r];
        ok = search(parts[m], &tables[m], o, around, path);
        if (!ok) break;
        again.push_back(std::move(path));
        around.clear();
        around = base;
        around.emplace_back(k, &toPark);
        for (std::size_t s = 0; s < again.size(); ++s)
          around.emplace_back(static_cast<std::size_t>(order[q + s]), &again[s]);
      }
      if (!ok) continue;
      Around others = base;
      for (std::size_t s = 0; s < again.size(); ++s)
        others.emplace_back(static_cast<std::size_t>(order[q + s]), &again[s]);
      MultiPartPlanOptions later = o;
      later.startTime = toPark.endTime();
      PosePath onward = aloneK;
      if (!search(PlanPart{part.footprint, toPark.waypoints().back(), part.goal, part.region},
                  nullptr, later, others, onward))
        continue;
      std::vector<Pose2> w = toPark.waypoints();
      std::vector<double> t = toPark.times();
      w.insert(w.end(), onward.waypoints().begin() + 1, onward.waypoints().end());
      t.insert(t.end(), onward.times().begin() + 1, onward.times().end());
      for (std::size_t s = 0; s < again.size(); ++s)
        paths[q + s] = std::move(again[s]);
      paths.emplace_back(std::move(w), std::move(t));
      ++plan.stepAsides;
      return true;
    }
  }
  return false;
}

/// The expansions of one joint search: options.maxJointExpansions for a pair alone, a tenth of
/// it (at least 1) @p around other parts (their arrivals put time into the joint states: the
/// search rarely ends within the full budget there, and each expansion sweeps against every
/// other part; measured on many_parts' 16 x 16 four-part tasks: a failed search of 50 000
/// expansions took 25 s).
inline long jointBudget(const MultiPartPlanOptions& o, bool around) {
  return around ? std::max(1L, o.maxJointExpansions / 10) : o.maxJointExpansions;
}

/// The expansions of one group search: options.maxGroupExpansions for a group alone, a
/// hundredth of it (at least 1) @p around other parts: there the search is repeated in every
/// restart and order sample (a group alone's result is kept), each expansion sweeps against the
/// others, and a tenth kept one 16 x 16 four-part plan of many_parts running for minutes.
inline long groupBudget(const MultiPartPlanOptions& o, bool around) {
  return around ? std::max(1L, o.maxGroupExpansions / 100) : o.maxGroupExpansions;
}

/// The instants, every half time step of @p path, at which @p shape along it comes closer than
/// the clearance to @p shapeB along @p pathB (each resting at its end after it): how much two
/// parts' ways conflict (an estimate for choosing a group, not a check of the plan).
inline int conflictSamples(const PlanarShape& shape, const PosePath& path,
                           const PlanarShape& shapeB, const PosePath& pathB,
                           const MultiPartPlanOptions& o) {
  int conflicts = 0;
  const double end = std::max(path.endTime(), pathB.endTime());
  for (double t = std::max(path.startTime(), pathB.startTime());; t += 0.5 * o.timeStep) {
    const double at = std::min(t, end);
    if (!keepsClearance(shape, path.pose(at), shapeB, pathB.pose(at), o.clearance)) ++conflicts;
    if (at >= end) return conflicts;
  }
}

/// A group search of three parts alone (no other part around), kept for the plan's later
/// attempts: its result does not depend on the order (the group is searched by part index).
struct GroupMemo {
  std::vector<int> group;  ///< the parts, ascending
  PartSearch::Outcome outcome = PartSearch::Outcome::kExhausted;
  std::vector<PosePath> paths;  ///< when found: one per part of group
};

/// The group repair (the file comment): part order[@p p], which found no path around the parts
/// before it (@p paths, in priority order), no step-aside and no joint repair with one other
/// part, is searched jointly (JointSearch) with the two parts its way alone (@p alone) conflicts
/// with most (conflictSamples() against an earlier part's path, a later part's way alone; ties:
/// the higher priority), around the paths of the earlier parts outside the group. On success
/// @p order puts the earlier parts outside the group first (their paths unchanged), then the
/// group's, then the later ones, and @p paths holds the paths of all but the later ones in that
/// order. @p group: the three parts (ascending; searched in that order, so that a search of the
/// three alone is the same in every attempt: kept in @p memo and not repeated), or empty when
/// fewer than three parts; @p proven: an exhausted search had no other part around (the three
/// alone: no joint path on the lattice).
/// @return kFound, kBudget if the search ran out of its budget, else kExhausted.
inline PartSearch::Outcome groupRepair(
    const std::vector<PlanPart>& parts, const MultiPartPlanOptions& o,
    const std::vector<LatticeDistances>& tables, std::vector<int>& order, std::size_t p,
    const std::vector<PosePath>& alone, std::vector<PosePath>& paths, long& left,
    MultiPartPlan& plan, std::vector<int>& group, bool& proven, std::vector<GroupMemo>& memo) {
  const std::size_t n = order.size();
  const auto k = static_cast<std::size_t>(order[p]);
  group.clear();
  proven = false;
  if (n < JointSearch::kMaxParts) return PartSearch::Outcome::kExhausted;
  std::vector<std::pair<int, std::size_t>> ranked;  // (conflicts, position in the order)
  for (std::size_t q = 0; q < n; ++q) {
    if (q == p) continue;
    const auto j = static_cast<std::size_t>(order[q]);
    ranked.emplace_back(conflictSamples(parts[k].footprint, alone[k], parts[j].footprint,
                                        q < p ? paths[q] : alone[j], o),
                        q);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<std::size_t> members{p, ranked[0].second, ranked[1].second};  // positions
  for (std::size_t q : members)
    group.push_back(order[q]);
  std::sort(group.begin(), group.end());
  auto inGroup = [&](std::size_t q) {
    return std::find(members.begin(), members.end(), q) != members.end();
  };
  bool around = false;
  for (std::size_t r = 0; r < p && !around; ++r)
    around = !inGroup(r);
  auto apply = [&](const std::vector<PosePath>& found) {
    std::vector<int> reordered;
    std::vector<PosePath> kept;
    reordered.reserve(n);
    kept.reserve(n);
    for (std::size_t r = 0; r < p; ++r)
      if (!inGroup(r)) {
        reordered.push_back(order[r]);
        kept.push_back(std::move(paths[r]));
      }
    for (std::size_t w = 0; w < group.size(); ++w) {
      reordered.push_back(group[w]);
      kept.push_back(found[w]);
    }
    for (std::size_t r = p + 1; r < n; ++r)
      if (!inGroup(r)) reordered.push_back(order[r]);
    order = std::move(reordered);
    paths = std::move(kept);
    ++plan.groupRepairs;
  };
  if (!around)
    for (const GroupMemo& known : memo)
      if (known.group == group) {
        proven = known.outcome == PartSearch::Outcome::kExhausted;
        if (known.outcome == PartSearch::Outcome::kFound) apply(known.paths);
        return known.outcome;
      }
  if (left <= 0) return PartSearch::Outcome::kBudget;
  std::vector<PlanReservation> reserved;
  for (std::size_t r = 0; r < p; ++r)
    if (!inGroup(r)) {
      const PlanarShape& shape = parts[static_cast<std::size_t>(order[r])].footprint;
      reserved.push_back(PlanReservation{&shape, &paths[r], pointSpeedOf(shape, paths[r])});
    }
  std::vector<const PlanPart*> who;
  std::vector<const LatticeDistances*> their;
  for (int m : group) {
    who.push_back(&parts[static_cast<std::size_t>(m)]);
    their.push_back(&tables[static_cast<std::size_t>(m)]);
  }
  JointSearch search(who, o, reserved, their);
  const long budget = std::min(groupBudget(o, around), left);
  // At most 10 joint states stored per expansion of the budget (64 bytes each, with the hash
  // map's entry about 130): 130 MB for a group alone at the default.
  const auto outcome = search.run(budget, static_cast<std::size_t>(budget) * 10);
  left -= search.expansions();
  plan.expansions += search.expansions();
  plan.shapeGaps += search.exactGaps();
  std::vector<PosePath> found;
  if (outcome == PartSearch::Outcome::kFound)
    for (std::size_t w = 0; w < group.size(); ++w)
      found.push_back(search.path(w));
  // A search cut by the plan's total, not by its own budget, may get further next time.
  if (!around && (outcome != PartSearch::Outcome::kBudget || budget == groupBudget(o, false)))
    memo.push_back(GroupMemo{group, outcome, found});
  proven = outcome == PartSearch::Outcome::kExhausted && !around;
  if (outcome == PartSearch::Outcome::kFound) apply(found);
  return outcome;
}

/// The joint repair (the file comment): part order[@p p], which found no path around the
/// parts before it (@p paths, in priority order) and no step-aside, is searched jointly
/// (JointSearch) with an earlier part order[q] whose path its path alone (@p aloneK) crosses
/// (if none does: each earlier part, highest priority first), around the paths of every other
/// earlier part. On success paths[q] holds order[q]'s new path and the part's own is at the
/// back. @p blocker: the last order[q] tried (-1: none); @p proven: an exhausted search had
/// no other part around (the pair alone on the array: no joint path on the lattice).
/// @return kFound, or kBudget if a search ran out of its budget, else kExhausted.
inline PartSearch::Outcome jointRepair(const std::vector<PlanPart>& parts,
                                       const MultiPartPlanOptions& o,
                                       const std::vector<LatticeDistances>& tables,
                                       const std::vector<int>& order, std::size_t p,
                                       const PosePath& aloneK, std::vector<PosePath>& paths,
                                       long& left, MultiPartPlan& plan, int& blocker,
                                       bool& proven) {
  const auto k = static_cast<std::size_t>(order[p]);
  std::vector<std::size_t> candidates;
  for (std::size_t q = 0; q < p; ++q) {
    long gaps = 0;
    if (!pathsKeepClearance(parts[k].footprint, aloneK,
                            parts[static_cast<std::size_t>(order[q])].footprint, paths[q], o, gaps))
      candidates.push_back(q);
  }
  if (candidates.empty())
    for (std::size_t q = 0; q < p; ++q)
      candidates.push_back(q);
  auto outcome = PartSearch::Outcome::kExhausted;
  blocker = -1;
  proven = false;
  std::vector<PlanReservation> reserved;
  reserved.reserve(p);
  const std::size_t tries = 2;  // joint searches at most (each costs up to its budget)
  if (candidates.size() > tries) candidates.resize(tries);
  for (std::size_t q : candidates) {
    if (left <= 0) return PartSearch::Outcome::kBudget;
    const auto j = static_cast<std::size_t>(order[q]);
    blocker = static_cast<int>(j);
    reserved.clear();
    for (std::size_t r = 0; r < p; ++r)
      if (r != q) {
        const PlanarShape& shape = parts[static_cast<std::size_t>(order[r])].footprint;
        reserved.push_back(PlanReservation{&shape, &paths[r], pointSpeedOf(shape, paths[r])});
      }
    JointSearch search(parts[j], parts[k], o, reserved, &tables[j], &tables[k]);
    const auto found = search.run(std::min(jointBudget(o, !reserved.empty()), left));
    left -= search.expansions();
    plan.expansions += search.expansions();
    plan.shapeGaps += search.exactGaps();
    if (found == PartSearch::Outcome::kFound) {
      paths[q] = search.path(0);
      paths.push_back(search.path(1));
      ++plan.jointRepairs;
      return found;
    }
    if (found == PartSearch::Outcome::kBudget) outcome = found;
    if (found == PartSearch::Outcome::kExhausted && reserved.empty()) {
      proven = true;
      return found;
    }
  }
  return outcome;
}

inline void checkPlanInput(const std::vector<PlanPart>& parts, const MultiPartPlanOptions& o,
                           const char* where) {
  DELTAARRAY_CHECK(!parts.empty(), where << ": expected at least one part, got none");
  for (std::size_t k = 0; k < parts.size(); ++k) {
    DELTAARRAY_CHECK(parts[k].start.isFinite() && parts[k].goal.isFinite(),
                     where << ": part " << k << " needs a finite start and goal, got "
                           << parts[k].start << " and " << parts[k].goal);
    checkPose(parts[k].start, where, "a part's start");
    checkPose(parts[k].goal, where, "a part's goal");
  }
  checkNonNegative(o.clearance, where, "options.clearance (m)");
  checkPositive(o.maxLinearSpeed, where, "options.maxLinearSpeed (m/s)");
  checkPositive(o.maxAngularSpeed, where, "options.maxAngularSpeed (rad/s)");
  checkPositive(o.positionStep, where, "options.positionStep (m)");
  DELTAARRAY_CHECK(
      std::isfinite(o.headingStep) && o.headingStep > 0.0 && o.headingStep <= 0.5 * kPi,
      where << ": options.headingStep (rad) must be in (0, pi / 2], got " << o.headingStep);
  checkPositive(o.timeStep, where, "options.timeStep (s)");
  checkPositive(o.sweptTolerance, where, "options.sweptTolerance (m)");
  DELTAARRAY_CHECK(
      o.maxExpansionsPerPart > 0,
      where << ": options.maxExpansionsPerPart must be > 0, got " << o.maxExpansionsPerPart);
  DELTAARRAY_CHECK(o.maxExpansionsTotal > 0, where
                                                 << ": options.maxExpansionsTotal must be > 0, got "
                                                 << o.maxExpansionsTotal);
  DELTAARRAY_CHECK(o.maxParkings >= 0,
                   where << ": options.maxParkings must be >= 0, got " << o.maxParkings);
  DELTAARRAY_CHECK(
      o.maxJointExpansions >= 0,
      where << ": options.maxJointExpansions must be >= 0, got " << o.maxJointExpansions);
  DELTAARRAY_CHECK(
      o.maxGroupExpansions >= 0,
      where << ": options.maxGroupExpansions must be >= 0, got " << o.maxGroupExpansions);
  DELTAARRAY_CHECK(o.orderSamples >= 0,
                   where << ": options.orderSamples must be >= 0, got " << o.orderSamples);
  DELTAARRAY_CHECK(std::isfinite(o.sampleAboveRatio) && o.sampleAboveRatio >= 1.0,
                   where << ": options.sampleAboveRatio must be >= 1, got " << o.sampleAboveRatio);
  DELTAARRAY_CHECK(
      o.maxExpansionsPerSample > 0,
      where << ": options.maxExpansionsPerSample must be > 0, got " << o.maxExpansionsPerSample);
  DELTAARRAY_CHECK(
      o.maxSampleExpansions >= 0,
      where << ": options.maxSampleExpansions must be >= 0, got " << o.maxSampleExpansions);
  DELTAARRAY_CHECK(o.maxRestarts >= -1,
                   where << ": options.maxRestarts must be >= 0 (or -1: the number of parts), got "
                         << o.maxRestarts);
  DELTAARRAY_CHECK(o.heuristic == PlanHeuristic::kLattice ||
                       o.heuristic == PlanHeuristic::kStraightLine ||
                       o.heuristic == PlanHeuristic::kNone,
                   where << ": options.heuristic must be lattice, straight_line or none, got "
                         << static_cast<int>(o.heuristic));
  checkTime(o.startTime, where, "options.startTime (s)");
}

/// The first status the starts and goals alone decide (kSolved: none).
inline MultiPartPlan checkLayout(const std::vector<PlanPart>& parts, double clearance) {
  MultiPartPlan plan;
  auto fail = [&](PlanStatus s, std::size_t k, const std::string& m) {
    plan.status = s;
    plan.part = static_cast<int>(k);
    plan.message = m;
    return plan;
  };
  for (int pass = 0; pass < 2; ++pass) {
    const bool starts = pass == 0;
    const char* what = starts ? "start" : "goal";
    const PlanStatus s = starts ? PlanStatus::kInfeasibleStart : PlanStatus::kInfeasibleGoal;
    for (std::size_t a = 0; a < parts.size(); ++a) {
      const Pose2& pa = starts ? parts[a].start : parts[a].goal;
      if (!parts[a].region.contains(pa.position())) {
        std::ostringstream m;
        m << "part " << a << ": its " << what << " " << pa << " lies outside its region";
        return fail(s, a, m.str());
      }
      for (std::size_t b = 0; b < a; ++b) {
        const Pose2& pb = starts ? parts[b].start : parts[b].goal;
        const ShapeGap g = shapeGap(parts[a].footprint, pa, parts[b].footprint, pb);
        if (g.overlap || g.distance < clearance) {
          std::ostringstream m;
          m << "part " << a << ": its " << what << " " << pa << " and part " << b << "'s " << pb
            << (g.overlap ? " overlap" : " are closer than the clearance") << " (gap " << g.distance
            << " m, clearance " << clearance << " m)";
          return fail(s, a, m.str());
        }
      }
    }
  }
  return plan;
}

}  // namespace detail

/// Conflict-free paths for @p parts (the file comment: prioritized planning over space-time
/// reservations with the step-aside and joint repairs, then the order samples). Every path keeps
/// each footprint's centre in its part's region, |v| <= options.maxLinearSpeed and |omega| <=
/// options.maxAngularSpeed (PosePath::maxLinearSpeed(), maxAngularSpeed()), and every pair of
/// footprints at least options.clearance - options.sweptTolerance apart at every instant (the
/// arrived ones at their goals for ever); each path ends at its part's exact goal position and a
/// heading equivalent to its goal's under the footprint's symmetry. An unplannable task is a
/// status, never an exception or a hang: kInfeasibleStart / kInfeasibleGoal from the layout,
/// kBudget when a search ran out of expansions (per part, per joint search or in total),
/// kInfeasiblePair when the joint search of two parts with no other part around exhausted (no
/// synchronized joint path on the lattice), kInfeasibleGroup when that of three did,
/// kDeadlock when every order tried left a part with
/// no path; MultiPartPlan::part and message name the part.
/// @param parts footprints, starts, goals and regions.
/// @param options clearance, caps, lattice, budgets, order, start time.
/// @throws invalid_argument naming planMultiPart for no parts, a non-finite start or goal or
///   one outside the position range, a negative clearance, a speed, step or tolerance that is
///   not > 0, a heading step above pi / 2, a budget that is not > 0, maxRestarts < -1,
///   maxParkings < 0, maxJointExpansions < 0, maxGroupExpansions < 0, orderSamples < 0,
///   sampleAboveRatio < 1, maxExpansionsPerSample <= 0, maxSampleExpansions < 0, or a start time
///   outside the time range (core/ranges.hpp).
inline MultiPartPlan planMultiPart(const std::vector<PlanPart>& parts,
                                   const MultiPartPlanOptions& options) {
  detail::checkPlanInput(parts, options, "planMultiPart");
  const std::size_t n = parts.size();
  MultiPartPlan plan = detail::checkLayout(parts, options.clearance);
  plan.aloneTimes.assign(n, std::numeric_limits<double>::quiet_NaN());
  if (!plan.solved()) return plan;
  long left = options.maxExpansionsTotal;
  auto budgetFor = [&] { return std::min(options.maxExpansionsPerPart, left); };
  // blocker: the part of the last joint repair tried (-1: none).
  // group: the parts of the last group repair tried (empty: none).
  auto failure = [&](detail::PartSearch::Outcome outcome, std::size_t k, bool alone,
                     std::size_t earlier, int blocker, const std::vector<int>& group) {
    std::ostringstream m;
    m << "part " << k;
    if (outcome == detail::PartSearch::Outcome::kBudget) {
      plan.status = PlanStatus::kBudget;
      if (left <= 0)
        m << ": no path within the plan's total budget of " << options.maxExpansionsTotal
          << " expansions";
      else if (group.size() == 3)
        m << ": no path within the budget of its group search with parts " << group[0] << ", "
          << group[1] << " and " << group[2]
          << " (options.maxGroupExpansions = " << options.maxGroupExpansions
          << ", a hundredth around other parts)";
      else if (blocker >= 0)
        m << ": no path within the budget of its joint search with part " << blocker
          << " (options.maxJointExpansions = " << options.maxJointExpansions
          << ", a tenth around other parts)";
      else
        m << ": no path within its budget of " << options.maxExpansionsPerPart << " expansions";
      m << (alone ? " (planned alone)" : "");
    } else if (alone) {
      plan.status = PlanStatus::kInfeasibleGoal;
      m << ": its goal " << parts[k].goal << " cannot be reached from its start " << parts[k].start
        << " inside its region, even alone";
    } else {
      plan.status = PlanStatus::kDeadlock;
      m << ": no path around the " << earlier
        << " parts planned before it (its goal or its way is blocked by them for ever), in "
           "every order tried";
    }
    plan.part = static_cast<int>(k);
    plan.message = m.str();
  };

  // Each part alone: its time alone, and the first order.
  const std::vector<detail::PlanReservation> none;
  std::vector<PosePath> alone;
  alone.reserve(n);
  std::vector<detail::LatticeDistances> tables;  // each part's heuristic, built once
  tables.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    detail::PartSearch search(parts[k], options, none);
    tables.push_back(search.distances());
    const auto outcome = search.run(budgetFor());
    left -= search.expansions();
    plan.expansions += search.expansions();
    plan.shapeGaps += search.exactGaps();
    if (outcome != detail::PartSearch::Outcome::kFound) {
      failure(outcome, k, true, 0, -1, {});
      return plan;
    }
    alone.push_back(search.path());
    plan.aloneTimes[k] = alone.back().endTime() - options.startTime;
  }
  std::vector<int> firstOrder(n);
  for (std::size_t k = 0; k < n; ++k)
    firstOrder[k] = static_cast<int>(k);
  if (options.order != PlanOrder::kGiven) {
    const bool longest = options.order != PlanOrder::kShortestFirst;
    std::stable_sort(firstOrder.begin(), firstOrder.end(), [&](int a, int b) {
      const double ta = plan.aloneTimes[static_cast<std::size_t>(a)];
      const double tb = plan.aloneTimes[static_cast<std::size_t>(b)];
      return longest ? ta > tb : ta < tb;
    });
  }
  if (options.order == PlanOrder::kDependencies)
    firstOrder = detail::dependencyOrder(parts, alone, firstOrder, options);

  const int maxRestarts = options.maxRestarts < 0 ? static_cast<int>(n) : options.maxRestarts;
  using Outcome = detail::PartSearch::Outcome;
  auto infeasiblePair = [&](std::size_t k, int blocker) {
    plan.status = PlanStatus::kInfeasiblePair;
    plan.part = static_cast<int>(k);
    std::ostringstream m;
    m << "part " << k << " and part " << blocker
      << " have no synchronized joint path to their goals on the lattice, even with no "
         "other part on the array (their joint search exhausted)";
    plan.message = m.str();
  };
  auto infeasibleGroup = [&](const std::vector<int>& group) {
    plan.status = PlanStatus::kInfeasibleGroup;
    plan.part = group.back();
    std::ostringstream m;
    m << "parts " << group[0] << ", " << group[1] << " and " << group[2]
      << " have no synchronized joint path to their goals on the lattice, even with no other "
         "part on the array (their group search exhausted)";
    plan.message = m.str();
  };
  std::vector<detail::GroupMemo> groupMemo;  // the group searches alone, for every attempt
  // One prioritized plan from the first order @p order (its re-prioritizations, step-asides
  // and joint repairs) into plan, spending left.
  auto attempt = [&](std::vector<int> order) {
    for (;;) {
      plan.order = order;
      std::vector<PosePath> paths;  // in priority order
      paths.reserve(n);
      std::vector<detail::PlanReservation> reserved;
      reserved.reserve(n);
      std::size_t failed = n;
      for (std::size_t p = 0; p < n; ++p) {
        const auto k = static_cast<std::size_t>(order[p]);
        detail::PartSearch search(parts[k], options, reserved, &tables[k]);
        const auto outcome = search.run(budgetFor());
        left -= search.expansions();
        plan.expansions += search.expansions();
        plan.shapeGaps += search.exactGaps();
        Outcome repair = outcome;
        int blocker = -1;
        bool proven = false;
        std::vector<int> group;  // the group repair's three parts (empty: none tried)
        bool groupProven = false;
        Outcome groupOutcome = Outcome::kExhausted;
        if (outcome == Outcome::kExhausted && options.maxParkings > 0 &&
            detail::stepAside(parts, options, tables, order, p, alone[k], paths, left, plan)) {
          // paths before p may have changed: point the reservations at them again below
        } else if (outcome == Outcome::kExhausted && options.maxJointExpansions > 0 &&
                   (repair = detail::jointRepair(parts, options, tables, order, p, alone[k], paths,
                                                 left, plan, blocker, proven)) == Outcome::kFound) {
          // the blocker's path changed: as after a step-aside
        } else if (outcome == Outcome::kExhausted && !proven && n >= 3 &&
                   options.maxGroupExpansions > 0 &&
                   (groupOutcome = detail::groupRepair(parts, options, tables, order, p, alone,
                                                       paths, left, plan, group, groupProven,
                                                       groupMemo)) == Outcome::kFound) {
          // the order and the paths before the group changed: p goes on after the group
          plan.order = order;
        } else if (outcome != Outcome::kFound) {
          if (proven) {
            infeasiblePair(k, blocker);
            return;
          }
          if (groupProven) {
            infeasibleGroup(group);
            return;
          }
          // A budget either repair ran out of is the failure's (not a proof of a deadlock);
          // the message names the group's when it was that one's.
          const bool groupBudget = !group.empty() && groupOutcome == Outcome::kBudget;
          if (groupBudget) repair = Outcome::kBudget;
          failure(repair, k, false, p, blocker, groupBudget ? group : std::vector<int>{});
          failed = p;
          // Two parts: the joint search was complete; no other order can do better.
          if (n == 2 && blocker >= 0) return;
          break;
        } else {
          paths.push_back(search.path());
        }
        // One reservation per path planned (a repair changed some, a group repair the order):
        // pointers into paths stay valid (reserved to n above).
        reserved.clear();
        for (std::size_t q = 0; q < paths.size(); ++q) {
          const PlanarShape& shape = parts[static_cast<std::size_t>(order[q])].footprint;
          reserved.push_back(
              detail::PlanReservation{&shape, &paths[q], detail::pointSpeedOf(shape, paths[q])});
        }
        p = paths.size() - 1;  // after a group repair, past its later member
      }
      if (failed == n) {
        plan.status = PlanStatus::kSolved;
        plan.part = -1;
        plan.message.clear();
        plan.makespan = 0.0;
        std::vector<const PosePath*> byPart(n, nullptr);
        for (std::size_t p = 0; p < n; ++p)
          byPart[static_cast<std::size_t>(order[p])] = &paths[p];
        for (std::size_t k = 0; k < n; ++k) {
          plan.paths.push_back(*byPart[k]);
          plan.makespan = std::max(plan.makespan, byPart[k]->endTime() - options.startTime);
        }
        return;
      }
      if (failed == 0 || plan.restarts >= maxRestarts || left <= 0) {
        // A deadlock of three or more parts: is it one pair's, with no other part at all? The
        // failed part with each other one alone: an exhausted search proves there is no
        // synchronized joint path for that pair.
        if (plan.status != PlanStatus::kDeadlock || options.maxJointExpansions == 0) return;
        const auto k = static_cast<std::size_t>(plan.part);
        for (std::size_t j = 0; j < n && left > 0; ++j) {
          if (j == k) continue;
          detail::JointSearch joint(parts[j], parts[k], options, none, &tables[j], &tables[k]);
          const auto found = joint.run(std::min(options.maxJointExpansions, left));
          left -= joint.expansions();
          plan.expansions += joint.expansions();
          plan.shapeGaps += joint.exactGaps();
          if (found == Outcome::kExhausted) {
            infeasiblePair(k, static_cast<int>(j));
            break;
          }
        }
        return;
      }
      const int k = order[failed];
      order.erase(order.begin() + static_cast<long>(failed));
      // Re-prioritize: the part that failed goes first.
      order.insert(order.begin(), k);
      ++plan.restarts;
    }
  };
  attempt(firstOrder);
  if (n < 2 || options.orderSamples == 0 || plan.status == PlanStatus::kInfeasiblePair ||
      plan.status == PlanStatus::kInfeasibleGroup)
    return plan;
  // Two parts searched jointly: the pair alone, whose joint search returned its earliest joint
  // arrival; the other order found no shorter one in any of many_parts' 11 such tasks.
  if (n == 2 && plan.jointRepairs > 0) return plan;
  // Order samples (the file comment): random first orders, each a whole attempt, together
  // within options.maxSampleExpansions and what is left of the plan's total; the first solved
  // plan of the smallest makespan is kept, a failure's status is the first attempt's.
  const double longest = plan.longestAloneTime();
  const double tolerance = 1e-9 * (1.0 + longest);  // a makespan at the longest alone: optimal
  MultiPartPlan best = plan;
  long sampleLeft = std::min(options.maxSampleExpansions, left);  // within the plan's total
  std::size_t permutations = 1;  // n!, capped: distinct first orders
  for (std::size_t m = 2; m <= n && permutations < 1000000; ++m)
    permutations *= m;
  std::vector<std::vector<int>> tried{firstOrder};
  Rng rng(options.orderSeed);
  MultiPartPlan totals = plan;  // the counters of every attempt
  for (int sample = 0; sample < options.orderSamples && sampleLeft > 0; ++sample) {
    if (best.solved() && best.makespan <= options.sampleAboveRatio * longest + tolerance) break;
    if (tried.size() >= permutations) break;
    std::vector<int> next = firstOrder;
    do {  // a first order not tried yet (Fisher-Yates on Rng: the same on every platform)
      for (std::size_t a = n - 1; a > 0; --a)
        std::swap(next[a], next[static_cast<std::size_t>(rng.below(a + 1))]);
    } while (std::find(tried.begin(), tried.end(), next) != tried.end());
    tried.push_back(next);
    plan = MultiPartPlan{};
    plan.aloneTimes = best.aloneTimes;
    left = std::min(options.maxExpansionsPerSample, sampleLeft);
    attempt(next);
    sampleLeft -= plan.expansions;
    ++totals.orderSamples;
    totals.expansions += plan.expansions;
    totals.shapeGaps += plan.shapeGaps;
    totals.restarts += plan.restarts;
    totals.stepAsides += plan.stepAsides;
    totals.jointRepairs += plan.jointRepairs;
    totals.groupRepairs += plan.groupRepairs;
    const bool proof = plan.status == PlanStatus::kInfeasiblePair ||
                       plan.status == PlanStatus::kInfeasibleGroup;  // whatever the order
    if ((plan.solved() && (!best.solved() || plan.makespan < best.makespan - tolerance)) ||
        (proof && !best.solved())) {
      best = std::move(plan);
      totals.bestSample = sample;
    }
    if (proof) break;
  }
  best.expansions = totals.expansions;
  best.shapeGaps = totals.shapeGaps;
  best.restarts = totals.restarts;
  best.stepAsides = totals.stepAsides;
  best.jointRepairs = totals.jointRepairs;
  best.groupRepairs = totals.groupRepairs;
  best.orderSamples = totals.orderSamples;
  best.bestSample = totals.bestSample;
  return best;
}

/// Re-planning from the measured poses (the file comment): planMultiPart() of @p parts with
/// each start replaced by @p current (one pose per part, measured at time @p t, s) and the
/// paths starting at @p t. Use: when a part's PathTracker::error(t, pose) exceeds the
/// caller's bound, call this with every part's measured pose and give each part a new
/// PathTracker on its new path; the goals and regions are unchanged.
/// @throws invalid_argument naming replanMultiPart for a number of poses other than the number
///   of parts, a non-finite t, or as planMultiPart.
inline MultiPartPlan replanMultiPart(std::vector<PlanPart> parts, const std::vector<Pose2>& current,
                                     double t, MultiPartPlanOptions options) {
  DELTAARRAY_CHECK(current.size() == parts.size(),
                   "replanMultiPart: expected one current pose per part ("
                       << parts.size() << "), got " << current.size());
  checkTime(t, "replanMultiPart", "time t (s)");
  for (std::size_t k = 0; k < parts.size(); ++k) {
    DELTAARRAY_CHECK(current[k].isFinite(), "replanMultiPart: current pose "
                                                << k << " must be finite, got " << current[k]);
    parts[k].start = current[k];
  }
  options.startTime = t;
  return planMultiPart(parts, options);
}

/// Refuses a task of several parts whose layout alone makes it impossible, before anything
/// runs (issue 28's bad input): a start or goal outside its part's region, two starts or two
/// goals that overlap or come closer than @p clearance (two parts given the same goal are
/// such goals). planMultiPart() reports the same cases as statuses (kInfeasibleStart,
/// kInfeasibleGoal), as a re-plan from measured poses must (a lagging part may have broken the
/// clearance: a state to handle, not a mistake); a caller that builds a task calls this first.
/// An array that cannot hold the parts is one of these cases: pairwise-clear starts are a
/// placement, so N parts that fit have one, and a layout that does not exist cannot be given.
/// @param parts footprints, starts, goals and regions.
/// @param clearance smallest gap between two footprints, m (>= 0).
/// @throws invalid_argument naming checkMultiPartTask and the part for any of the above, or as
///   planMultiPart's input checks (no parts, non-finite poses, a negative clearance).
inline void checkMultiPartTask(const std::vector<PlanPart>& parts, double clearance) {
  MultiPartPlanOptions o;
  o.clearance = clearance;
  detail::checkPlanInput(parts, o, "checkMultiPartTask");
  const MultiPartPlan layout = detail::checkLayout(parts, clearance);
  DELTAARRAY_CHECK(layout.solved(),
                   "checkMultiPartTask: expected starts and goals inside their "
                   "regions and at least the clearance apart, got "
                       << layout.message);
}

/// A part already planned, as a later part sees it (planPartAround()): its footprint and its
/// path, resting at the path's end pose after its end.
struct ReservedPart {
  PlanarShape footprint;  ///< body frame at its centroid (ObjectSpec::footprintShape())
  PosePath path;          ///< its plan, in the controller's time
};

/// A stream's step of prioritized planning (a newly fed part planned around the parts already
/// moving, whose paths stay as they are): @p part planned by the same space-time A* as
/// planMultiPart() (one search, no restart or step-aside: the others are fixed) around
/// @p reserved, from options.startTime. Since every reserved path is kept and the new one
/// keeps options.clearance from each at every instant (within options.sweptTolerance), a set
/// of paths conflict-free before stays so with it; re-planning one part of such a set around
/// all the others keeps it so too. A reserved part rests at its path's end for ever: a part
/// that leaves the array (taken off at an exit) is given a path that ends off it.
/// @param part footprint, start, goal and region of the new part.
/// @param reserved the parts already planned (their paths may start before startTime).
/// @param options clearance, caps, lattice, options.maxExpansionsPerPart as the budget, start
///   time (maxExpansionsTotal, order, maxRestarts, maxParkings and the order samples are not used).
/// @return kSolved with one path; kInfeasibleStart for a start outside the region or closer
///   than the clearance to a reserved part at the start time; kInfeasibleGoal for a goal
///   outside the region; kBudget, or kDeadlock when no path exists around the reservations
///   (on the lattice); part 0 and a message naming the reserved part or the budget.
/// @throws invalid_argument naming planPartAround as planMultiPart for the part and options.
inline MultiPartPlan planPartAround(const PlanPart& part, const std::vector<ReservedPart>& reserved,
                                    const MultiPartPlanOptions& options) {
  const std::vector<PlanPart> one{part};
  detail::checkPlanInput(one, options, "planPartAround");
  MultiPartPlan plan = detail::checkLayout(one, options.clearance);
  plan.aloneTimes.assign(1, std::numeric_limits<double>::quiet_NaN());
  if (!plan.solved()) return plan;
  for (std::size_t r = 0; r < reserved.size(); ++r) {
    const Pose2 at = reserved[r].path.pose(options.startTime);
    if (!detail::keepsClearance(part.footprint, part.start, reserved[r].footprint, at,
                                options.clearance)) {
      std::ostringstream m;
      m << "part 0: its start " << part.start << " is closer than the clearance "
        << options.clearance << " m to reserved part " << r << " at " << at
        << " (t = " << options.startTime << " s)";
      plan.status = PlanStatus::kInfeasibleStart;
      plan.part = 0;
      plan.message = m.str();
      return plan;
    }
  }
  std::vector<detail::PlanReservation> around;
  around.reserve(reserved.size());
  for (const ReservedPart& r : reserved)
    around.push_back(
        detail::PlanReservation{&r.footprint, &r.path, detail::pointSpeedOf(r.footprint, r.path)});
  detail::PartSearch search(part, options, around);
  const auto outcome = search.run(options.maxExpansionsPerPart);
  plan.expansions = search.expansions();
  plan.shapeGaps = search.exactGaps();
  plan.order = {0};
  if (outcome != detail::PartSearch::Outcome::kFound) {
    std::ostringstream m;
    plan.part = 0;
    if (outcome == detail::PartSearch::Outcome::kBudget) {
      plan.status = PlanStatus::kBudget;
      m << "part 0: no path within its budget of " << options.maxExpansionsPerPart
        << " expansions around " << reserved.size() << " reserved parts";
    } else {
      plan.status = PlanStatus::kDeadlock;
      m << "part 0: no path around the " << reserved.size()
        << " reserved parts (its goal or its way is blocked by them for ever)";
    }
    plan.message = m.str();
    return plan;
  }
  plan.paths.push_back(search.path());
  plan.makespan = plan.paths[0].endTime() - options.startTime;
  return plan;
}

}  // namespace deltaarray
