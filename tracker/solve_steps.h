// The steps of the tracker's damped Gauss-Newton solve (Tracker::Solve), each a function that a
// unit test can hold to its definition, in the order Ceres's TrustRegionMinimizer reads:
// residual rows and their Jacobians, robust scales, normal equations, a damped step that is
// accepted only when it lowers the robust cost, and the summary of the accepted state.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "body/body_model.h"
#include "body/camera.h"

namespace skiskill {

constexpr int kMaxPartDofs = 10;  // trunk 6 + hip 3 + knee 1: the most DOFs that move one part

using DofMatrix = Eigen::Matrix<double, kNumDofs, kNumDofs>;

// One linearised brightness-constancy equation (eq. 3) of one surface point.
struct Row {
  int part = 0;
  int set = 0;           // which template: 0 the previous frame's, 1 the first frame's (anchors)
  float residual = 0;    // grey levels: the image at the point's pixel minus its template
  float template_grey = 0;  // the template (grey levels)
  float weight_set = 1;  // 1 for frame-to-frame points, anchor_weight for first-frame anchors
  std::array<double, kMaxPartDofs> jacobian{};  // d residual / d q over part_dofs[part], in order
  // The surface's unit normal in the world now (at the row's pose) and where its template was
  // seen; zero when the point has none (ApplyShading leaves such a row alone).
  std::array<float, 3> normal_now_in_world{}, normal_seen_in_world{};
};

// The median of *values (reordered); 0 when empty.
double Median(std::vector<double>* values);

// o x a for each rotational DOF (a its axis, o a point on it), from `data`: what
// IntensityJacobian needs once per pose rather than once per point.
std::array<Eigen::Vector3d, kNumDofs> DofMoments(const BodyData& data);

// d(intensity)/dq at the DOFs `dofs` of a point at point_in_world whose image gradient is
// (ix, iy) grey levels/px: the gradient times d(pixel)/d(point) (eq. 3) times the point's
// Jacobian (eq. 5), g·(a x (p - o)) = a·(p x g) + (o x a)·g for a rotation. Equals
// (ix, iy) · camera.ProjectWithJacobian · PointJacobian (checked by the unit tests).
void IntensityJacobian(const Camera& camera, const BodyData& data,
                       const std::array<Eigen::Vector3d, kNumDofs>& moments,
                       const std::vector<int>& dofs, const Eigen::Vector3d& point_in_world,
                       double ix, double iy, double* jacobian);

// Brightness change per part (shading as a part turns to or from the light, exposure): how far
// CompensateBrightness lets a part's gain go, and when it fits one.
struct BrightnessOptions {
  double min_gain = 0.5, max_gain = 2.0;  // the gain's range (a clamped gain is held there)
  double min_template_std_grey = 3;  // a flatter template gets an offset only: no gain to see
  int min_rows_for_gain = 12;        // fewer rows: an offset only
  int min_rows_for_offset = 4;       // fewer rows: left as they are
  double trim_scales = 3;  // rows beyond this many robust scales of the first fit are left out
  // Also the frame-to-frame rows (set 0), not only the first-frame anchors (set 1).
  bool frame_to_frame = false;
};

// For each part and template set, the gain a and offset b that map the templates T onto the
// samples (least squares on the rows within trim_scales of a first fit, so that an occluded
// patch does not set them), taken out: residual r = S - T becomes S - (a T + b), and the Jacobian
// J becomes (I - P) J, P the projection onto span(T, 1) over the fitted rows (variable
// projection: with the templates fixed, P does not depend on the pose, so (I - P) J is the
// compensated residual's exact Jacobian, trimmed rows included: they move with a and b too).
// What the pose explains is then only what a change of the part's brightness cannot.
void CompensateBrightness(const BrightnessOptions& options, std::vector<Row>* rows);

// How far each part's brightness has moved from its first-frame appearance, as a share of it:
// over the part's anchor rows (set 1), the mean sample less the mean template over the mean
// template, on the rows CompensateBrightness's robust gain-and-offset fit keeps (an occluded
// patch is left out), for a part with at least options.min_rows_for_gain anchor rows (else 0). A
// part turning to or from the light, or a change of exposure, moves it; zero-mean sensor noise
// does not, nor do blur or JPEG, which change a texture's contrast but not its mean. The rows
// must be uncompensated (before CompensateBrightness or ApplyShading).
std::array<double, kNumParts> PartBrightnessChanges(const BrightnessOptions& options,
                                                    const std::vector<Row>& rows);

// Shading by one distant light shared by every part (FitShading, ApplyShading): a surface point of
// albedo A and world normal n is seen as A s(n), with s(n) = 1 + sum_j c_j Y_j(n) in the real
// spherical harmonics of order 1 (Y = nx, ny, nz: a directional light and an ambient term, 3
// coefficients) or 2 (adding nx ny, nx nz, ny nz, nx² - ny², 3 nz² - 1: 8, which holds a Lambertian
// surface under any distant lighting to a few percent, Basri & Jacobs 2003). The light is fixed in
// the world and in time (the sun over a clip), so a part turning changes its brightness only as its
// normals say: a part's mean brightness against the background stays a cue, unlike with a free
// gain and offset per part.
struct ShadingOptions {
  int order = 2;           // 1 or 2: the spherical harmonics' order
  int min_rows = 50;       // fewer anchor rows with normals: no fit, rows left alone
  double trim_scales = 3;  // rows beyond this many robust scales of the first fit are left out
  // A ridge prior on each c_j (unitless), so that a light the normals do not yet see (no part has
  // turned much) stays near none: at 2, a skier's first frames once fitted a light opposite to
  // the true one, and held it (docs/tracker.md).
  double coefficient_sigma = 0.5;
  double min_shading = 0.1;  // s(n) is floored here (a fit must not divide by ~0)
  // How many anchor rows one independent error spans: neighbouring anchors' misfits are alike
  // (a texture misfit covers a patch of about 5 x 5 samples), so that the fit, and what it says
  // of the light (the information pooled over frames), counts rows / this many errors.
  double rows_per_independent_error = 25;
  // The light is held in each frame's solve, so that the solve cannot trade a pose for a light,
  // and fitted after it at the solved pose, with the earlier frames' light as its prior and their
  // information times (1 - 1/memory_frames): about this many frames make the light, so that an
  // early fit from parts that had hardly turned is outgrown.
  double memory_frames = 30;
};

// A fitted light.
struct ShadingFit {
  int rows = 0;                          // the anchor rows it was fitted on (after trimming)
  std::array<double, 8> coefficients{};  // c_j; the first 3 at order 1
  // What the rows (and the prior) say of c: the Gauss-Newton normal matrix in units of the rows'
  // robust scale (the top-left 3x3 at order 1).
  Eigen::Matrix<double, 8, 8> information = Eigen::Matrix<double, 8, 8>::Zero();
};

// The spherical-harmonic basis Y_j(n) of `order` (3 or 8 values into y) and, when gradient is not
// null, dY_j/dn (3 per j, row-major).
int ShadingBasis(int order, const Eigen::Vector3d& n, double* y, double* gradient);

// The light c that makes the first-frame anchors' (set 1) rows with normals agree: the least
// squares of S - T s(n_now) / s(n_seen) over c (Gauss-Newton, three steps a round; robust: twice,
// the rows beyond trim_scales robust scales left out and fitted again), under the ridge prior
// (coefficient_sigma) and, when `prior` is given, its light with its information (a light known
// from earlier frames). False, and *fit the prior's light (or none), when too few rows have
// normals or the fit is not finite.
bool FitShading(const ShadingOptions& options, const std::vector<Row>& rows,
                const ShadingFit* prior, ShadingFit* fit);

// The rows FitShading uses, compensated for light `coefficients`: each residual becomes
// S - T s(n_now) / s(n_seen), and its Jacobian dS/dq - T / s(n_seen) ds(n_now)/dq with the light
// held, where a rotation about axis a turns the normal by a x n (`data`'s axes; `part_dofs` as
// the rows'). Other rows are left as they are.
void ApplyShading(const ShadingOptions& options, const std::array<double, 8>& coefficients,
                  const BodyData& data, const std::array<std::vector<int>, kNumParts>& part_dofs,
                  std::vector<Row>* rows);

// Robust residual scale per part: 1.4826 x the median |residual| of the part's rows, floored at
// min_scale (grey levels); parts without rows get min_scale. `scratch` is reused storage.
std::array<double, kNumParts> RobustScales(const std::vector<Row>& rows, double min_scale,
                                           std::array<std::vector<double>, kNumParts>* scratch);

// The Huber cost of the rows, sum of weight_set · rho(|r| / scale), rho(u) = u²/2 for u <= k,
// k u - k²/2 beyond: the cost whose IRLS weights NormalEquations uses.
double RobustCost(const std::vector<Row>& rows, const std::array<double, kNumParts>& scales,
                  double huber_k);

struct NormalEquations {
  DofMatrix hessian = DofMatrix::Zero();   // J^T W J, symmetric, grey-level units
  DofVector gradient = DofVector::Zero();  // J^T W r
  double cost = 0;                         // RobustCost of the rows
  double inlier_square_sum = 0;            // sum of r² over rows within 3 scales (grey²)
  int inliers = 0;
  int rows = 0;
};

// J^T W J and J^T W r with IRLS Huber weights w = weight_set · huber(|r|/s) / s².
void BuildNormalEquations(const std::vector<Row>& rows, const std::array<double, kNumParts>& scales,
                          const std::array<std::vector<int>, kNumParts>& part_dofs, double huber_k,
                          NormalEquations* equations);

// The Levenberg-Marquardt step of (A + lambda D) step = -gradient, with the frozen DOFs held at
// zero. D is Marquardt's diag(A), except that the pelvis's horizontal position (trunk.tx,
// trunk.ty) is scaled by its whole 2x2 block of A, so that the step does not depend on which way
// the world's horizontal axes point (it turns with them). False when the step is not finite (a
// singular or non-finite system): *step is then unusable and the caller must not move.
bool DampedStep(const DofMatrix& A, const DofVector& gradient, double lambda,
                const std::array<bool, kNumDofs>& frozen, DofVector* step);

// The standard errors (sqrt of diag A⁻¹) and the condition number of A scaled to unit diagonal.
// False when A is not positive definite or either is not finite.
bool Uncertainty(const DofMatrix& A, std::array<double, kNumDofs>* standard_error,
                 double* condition_number);

}  // namespace skiskill
