#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "walktune/objective/cycle_target.h"
#include "walktune/procedure/walk_procedure.h"
#include "walktune/tune/objective_interface.h"

// Eq. 1 of the paper: f(A) = sum_i sum_j w_j || p_j(P_A[i]) - p_j(M[i]) ||, i over the K frames of one
// cycle, j over every joint of the clip's skeleton (the procedure drives the clip's own skeleton, so
// joints correspond one to one). P_A is expressed in the walking frame exactly as the target is: its
// frame k, at phase k / K, has the steady progression 2 L k / K (L = step length) removed along +Y.
//
// Cost. A full evaluation runs the procedure on every frame, FK over the flat parents array and the
// distances; the FK runs over frames in the widest registers the CPU has (same bits at every width).
// A proposal that changes a few parameters recomputes only what they influence (see
// walktune::Influence): the frames of their phase intervals, the joint groups they drive and the FK
// subtrees below those groups, resampling only the channels the parameters enter (the others come
// from per-frame channel samples kept with the state). It works in a second set of buffers; accepting
// it swaps the two sets, and the next proposal brings the other set up to date outside its own region. Per-frame sums are kept and the total is always
// re-added in frame order from them, so a proposal's value is a full evaluation's to rounding (1e-16
// relative measured) and nothing drifts over millions of accepted moves.
namespace walktune {
namespace objective_internal {
struct FkKernel;
}

// How well a parameter set fits, in metres.
struct FitReport {
  double objective = 0.0;
  double mpjpe_m = 0.0;              // Mean over frames and body joints (BodyJoints) of the unweighted distance.
  double max_joint_error_m = 0.0;    // Largest per-joint mean distance (the worst-fitting joint).
  int worst_joint = -1;
  double peak_error_m = 0.0;         // Largest distance of any joint on any frame.
  std::vector<double> joint_errors_m;  // Per joint, mean over frames.
};

class WalkObjective final : public IncrementalObjective {
 public:
  // `skeleton` and `roles` are copied. `weights` has one entry per joint (walktune::JointWeights).
  // Throws walktune::Error when the rig cannot be built or sizes disagree.
  WalkObjective(const Skeleton& skeleton, const RoleMap& roles, CycleTarget target, std::vector<double> weights);
  WalkObjective(const WalkObjective&);
  ~WalkObjective() override;

  int dimension() const override { return kParamCount; }
  const std::vector<double>& lower() const override;
  const std::vector<double>& upper() const override;
  // Throws walktune::Error naming the parameter when x is of the wrong size, not finite or out of bounds.
  double Reset(const std::vector<double>& x) override;
  double Propose(const int* indices, const double* values, int count) override;
  void Accept() override;
  const std::vector<double>& state() const override { return x_; }
  std::unique_ptr<IncrementalObjective> Clone() const override;

  // Holds parameter `index` at `value` for whoever optimises this objective (and its clones): its lower
  // and upper bounds both become `value`, so the annealer leaves it there. The current state is reset
  // with the parameter at that value. Throws walktune::Error naming the parameter when the index or the
  // value is outside the parameter table.
  void Hold(int index, double value);

  // Full evaluation at x without changing the current state (uses a scratch copy).
  double Evaluate(const std::vector<double>& x) const;
  // Value of the current state.
  double value() const { return total_; }
  // Fit of the current state.
  FitReport Report() const;

  // The procedure's world positions of the current state in the walking frame, [k * J + j].
  std::vector<Eigen::Vector3d> ProcedurePositions() const;
  const CycleTarget& target() const;
  const Skeleton& skeleton() const;
  const std::vector<double>& weights() const;
  int frames_per_cycle() const;
  int joint_count() const;

  // The FK + distance half of a full evaluation on given local poses ([k * J + j], as WalkPoseJob
  // writes them into Eigen arrays) and step length (metres). Copies them into the objective's layout
  // first (see FkDistanceOfState).
  double FkDistance(const Eigen::Vector3d* local_translations, const Eigen::Quaterniond* local_rotations,
                    double step_length_m) const;
  // The FK + distance half of a full evaluation on the current state's local poses as the objective
  // holds them (the pose job writes them in that layout): what the numpy benchmark reimplements.
  double FkDistanceOfState(double step_length_m) const;
  // Vector widths (doubles per register) the FK runs at in this build on this CPU, narrowest first: 1
  // (plain doubles), 2 (SSE2), 4 (AVX2), 8 (AVX-512). An objective starts with the widest; all give the
  // same bits.
  static std::vector<int> SupportedFkWidths();
  // Runs this objective's FK at `width` from now on (tests, benchmarks). Throws walktune::Error when
  // the width is not supported.
  void SetFkWidth(int width);
  int fk_width() const;
  // Local poses of the current state, [k * J + j] (copies, for tests and the benchmark).
  std::vector<Eigen::Vector3d> local_translations() const;
  std::vector<Eigen::Quaterniond> local_rotations() const;

  struct Data;  // Immutable, shared between clones.

 private:
  // 64-byte aligned storage: the FK's registers of eight frames then never straddle cache lines.
  template <typename T>
  struct CacheLineAllocator {
    using value_type = T;
    CacheLineAllocator() = default;
    template <typename U>
    CacheLineAllocator(const CacheLineAllocator<U>&) {}
    T* allocate(size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
    void deallocate(T* p, size_t) { ::operator delete(p, std::align_val_t(64)); }
    friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
    friend bool operator!=(const CacheLineAllocator&, const CacheLineAllocator&) { return false; }
  };
  using AlignedDoubles = std::vector<double, CacheLineAllocator<double>>;

  // Cached state of one evaluation, all joint-major structure-of-arrays over frames with a field stride
  // S (K rounded up to whole registers): local poses pose[(j * kPoseFieldCount + field) * S + k], as the
  // pose job writes them; FK results fk[(j * kFkFields + field) * S + k]. The FK loop then runs over
  // independent frames with aligned loads, and a proposal touches contiguous frame ranges.
  struct Buffers {
    AlignedDoubles pose;               // Local translation and pose rotation per joint.
    AlignedDoubles fk;                 // World position, world rotation and weighted distance per joint.
    std::vector<double> frame_sum;     // Per frame, summed over joints in index order.
    AlignedDoubles progression;        // Scratch: the walking frame's progression per frame.
    std::vector<WalkChannelSamples> channels;  // The pose job's channel samples per frame.
    std::vector<procedure_internal::FrameTargets> targets;  // And its plan of each frame.
  };
  struct FrameRange {
    int first, end;
  };
  struct FkScratch;

  void FullEvaluate(const std::vector<double>& x, Buffers* b) const;
  // FK, distances and frame sums of `joints` on the frames of `ranges` (their parents up to date).
  void UpdateFrames(const std::vector<FrameRange>& ranges, const std::vector<int>& joints, double step_length_m,
                    Buffers* b) const;
  double StepLengthMetres(const std::vector<double>& x) const;
  // Frames (a phase-interval mask) and joints (a JointGroup mask: the groups' local poses, the FK of
  // their subtrees) that a proposal recomputes.
  struct Region {
    uint32_t intervals = 0, groups = 0;
  };
  void CopyRegion(const Buffers& from, Buffers* to, Region region, Region skip) const;
  void SyncProposalBuffers(Region next);

  std::shared_ptr<const Data> data_;
  std::vector<double> lower_, upper_;  // The table's bounds, narrowed by Hold().
  const objective_internal::FkKernel* fk_ = nullptr;  // Static lifetime.
  std::vector<double> x_, xp_;
  Buffers cur_, prop_;
  double total_ = 0.0, prop_total_ = 0.0;
  // Since Reset, prop_ may differ from cur_ anywhere.
  bool prop_stale_ = false;
  // Else where it may differ: the last proposal's region (its values if it is pending, the state
  // before it if it was accepted). The next proposal brings prop_ up to date there.
  Region dirty_;
  bool pending_ = false;  // A proposal not yet accepted or discarded.
  std::vector<int> pending_indices_;
};

}  // namespace walktune
