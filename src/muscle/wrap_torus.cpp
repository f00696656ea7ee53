// WrapTorus as OpenSim 4 wraps it (WrapTorus::wrapLine). OpenSim does not wrap over the torus
// surface: it finds where the segment passes nearest the tube's centre circle (radius
// outer_radius in the torus z = 0 plane), puts a 10 km WrapCylinder of radius inner_radius there,
// tangent to that circle, and wraps the segment over the cylinder side that faces the torus axis
// (the cylinder's +x quadrant: inside the hole). The nearest point comes from a 1-D
// Levenberg-Marquardt solve (OpenSim's MINPACK lmdif port) from each end of the segment; the
// solver is reproduced step for step below so the same stationary point is found in the same
// number of steps, and so the same cylinder pose and path as OpenSim's.
#include <cmath>

#include "wrap_object.h"

namespace rtmsk::muscle::detail {
namespace {

using SimTK::Vec3;

int dsign(double a) { return a >= 0.0 ? 1 : -1; }  // OpenSim's DSIGN

// The residual OpenSim's WrapTorus::calcCircleResids drives to zero along the line a + u*n (n
// unit, u in metres from a). It is the u-derivative of |p|^2 - 4 R rho, rho = distance of p from
// the torus axis: the stationarity condition of the distance to a circle of radius 2R, not R
// (OpenSim's derivative of the circle term carries an extra factor 2). Kept, with OpenSim's
// operation order, for identical results.
struct CircleLine {
  Vec3 a, n;
  double radius;
  double operator()(double u) const {
    const double c2 = 2.0 * (a[0] * n[0] + a[1] * n[1] + a[2] * n[2]);
    const double c3 = a[0] * n[0] + a[1] * n[1];
    const double c4 = n[0] * n[0] + n[1] * n[1];
    const double c5 = a[0] * a[0] + a[1] * a[1];
    return c2 + 2.0 * u -
           2.0 * radius * (2.0 * c4 * u + 2.0 * c3) / std::sqrt(u * u * c4 + 2.0 * c3 * u + c5);
  }
};

double maxOf(double a, double b) { return a >= b ? a : b; }  // MINPACK's dmax1 / dmin1
double minOf(double a, double b) { return a <= b ? a : b; }

// MINPACK lmpar for one unknown: the Levenberg-Marquardt parameter `par` and step `x` (lmdif steps
// by -x) for the 1x1 QR factor r, scaling diag and Q^T f = qtb, such that |diag x| is within 10%
// of delta, or par = 0 when the Gauss-Newton step is short enough.
double lmStep(double r, double diag, double qtb, double delta, double& par) {
  constexpr double kDwarf = 1.0e-38;
  const double gn = r == 0.0 ? 0.0 : qtb / r;
  double dxnorm = std::fabs(diag * gn);
  double fp = dxnorm - delta;
  if (fp <= 0.1 * delta) {
    par = 0.0;
    return gn;
  }
  double parl = 0.0;
  if (r != 0.0) {
    const double t = std::fabs(diag * (diag * gn / dxnorm) / r);
    parl = ((fp / delta) / t) / t;
  }
  const double gnorm = std::fabs(r * qtb / diag);
  double paru = gnorm / delta;
  if (paru == 0.0) paru = kDwarf / minOf(delta, 0.1);
  par = maxOf(par, parl);
  par = minOf(par, paru);
  if (par == 0.0) par = gnorm / dxnorm;
  double x = gn;
  for (int iter = 1;; ++iter) {
    if (par == 0.0) par = maxOf(kDwarf, 0.001 * paru);
    // qrsolv: one Givens rotation folds sqrt(par)*diag into r.
    const double d = std::sqrt(par) * diag;
    double sdiag = r, wa = qtb;
    if (d != 0.0) {
      double c, s;
      if (std::fabs(r) < std::fabs(d)) {
        const double cotan = r / d;
        s = 0.5 / std::sqrt(0.25 + 0.25 * cotan * cotan);
        c = s * cotan;
      } else {
        const double tan = d / r;
        c = 0.5 / std::sqrt(0.25 + 0.25 * tan * tan);
        s = c * tan;
      }
      sdiag = c * r + s * d;
      wa = c * wa + s * 0.0;
    }
    x = sdiag == 0.0 ? 0.0 : wa / sdiag;
    dxnorm = std::fabs(diag * x);
    const double fp_old = fp;
    fp = dxnorm - delta;
    if (std::fabs(fp) <= 0.1 * delta || (parl == 0.0 && fp <= fp_old && fp_old < 0.0) || iter == 10)
      break;
    const double t = std::fabs(diag * (diag * x / dxnorm) / sdiag);
    const double parc = ((fp / delta) / t) / t;
    if (fp > 0.0) parl = maxOf(parl, par);
    if (fp < 0.0) paru = minOf(paru, par);
    par = maxOf(parl, par + parc);
  }
  return x;
}

// OpenSim's lmdif_C for one residual of one unknown from u = 0, with the options WrapTorus passes
// (ftol = xtol = 1e-4, gtol = 0, 500 evaluations, mode 1, factor 0.2) and OpenSim's changes to
// MINPACK (forward-difference step fixed at 1e-5, step bound reset to `factor` when factor*|Dx|
// <= 1e-4, Jacobian evaluations not counted).
double solveLm(const CircleLine& f) {
  constexpr double kFtol = 1e-4, kXtol = 1e-4, kFactor = 0.2, kStep = 1e-5, kMachEps = 1.2e-16;
  constexpr int kMaxEvaluations = 500;
  double x = 0.0;
  double fx = f(x);
  int evaluations = 1;
  double fnorm = std::fabs(fx);
  double par = 0.0, delta = 0.0, diag = 1.0, xnorm = 0.0;
  for (int iter = 1;;) {
    const double jac = (f(x + kStep) - fx) / kStep;
    const double jnorm = std::fabs(jac);
    if (iter == 1) {
      diag = jnorm == 0.0 ? 1.0 : jnorm;
      xnorm = std::fabs(diag * x);
      delta = kFactor * xnorm;
      if (std::fabs(delta) <= 1e-4) delta = kFactor;
    }
    // Householder QR of the 1x1 Jacobian: r = -jac, Q^T f = -f. The scaled gradient is zero (the
    // gtol = 0 test stops) when f or the Jacobian is.
    if (fnorm == 0.0 || jnorm == 0.0) return x;
    const double r = -jac, qtf = -fx;
    diag = maxOf(diag, jnorm);
    for (;;) {
      const double p = -lmStep(r, diag, qtf, delta, par);
      const double pnorm = std::fabs(diag * p);
      if (iter == 1) delta = minOf(delta, pnorm);
      const double x1 = x + p;
      const double f1 = f(x1);
      ++evaluations;
      const double fnorm1 = std::fabs(f1);
      double actred = -1.0;
      if (0.1 * fnorm1 < fnorm) {
        const double t = fnorm1 / fnorm;
        actred = 1.0 - t * t;
      }
      const double t1 = std::fabs(r * p) / fnorm;
      const double t2 = (std::sqrt(par) * pnorm) / fnorm;
      const double prered = t1 * t1 + (t2 * t2) / 0.5;
      const double dirder = -(t1 * t1 + t2 * t2);
      const double ratio = prered != 0.0 ? actred / prered : 0.0;
      if (ratio <= 0.25) {
        double t = actred >= 0.0 ? 0.5 : 0.5 * dirder / (dirder + 0.5 * actred);
        if (0.1 * fnorm1 >= fnorm || t < 0.1) t = 0.1;
        delta = t * minOf(delta, pnorm / 0.1);
        par = par / t;
      } else if (par == 0.0 || ratio >= 0.75) {
        delta = pnorm / 0.5;
        par = 0.5 * par;
      }
      if (ratio >= 1e-4) {
        x = x1;
        fx = f1;
        xnorm = std::fabs(diag * x);
        fnorm = fnorm1;
        ++iter;
      }
      const bool small_reduction =
          std::fabs(actred) <= kFtol && prered <= kFtol && 0.5 * ratio <= 1;
      if (small_reduction || delta <= kXtol * xnorm) return x;
      if (evaluations >= kMaxEvaluations) return x;
      if (std::fabs(actred) <= kMachEps && prered <= kMachEps && 0.5 * ratio <= 1) return x;
      if (delta <= kMachEps * xnorm) return x;
      if (ratio >= 1e-4) break;  // next outer iteration (new Jacobian)
    }
  }
}

// Point of line a->b where OpenSim's solve from `a` stops, and its distance to the circle.
Vec3 nearPoint(double radius, const Vec3& a, const Vec3& b, double& distance) {
  const Vec3 d = b - a;
  const double mag = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  const Vec3 n(d[0] / mag, d[1] / mag, d[2] / mag);
  const double u = solveLm(CircleLine{a, n, radius});
  const Vec3 p(a[0] + u * n[0], a[1] + u * n[1], a[2] + u * n[2]);
  distance = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] + radius * radius -
                       2.0 * radius * std::sqrt(p[0] * p[0] + p[1] * p[1]));
  return p;
}

// OpenSim's WrapTorus::findClosestPoint: the circle point nearest the segment, from the better of
// the two one-sided solves; with a quadrant, a solve landing on the wrong side is ignored and
// false (no wrap) returned when both do.
bool closestCirclePoint(const WrapObjectSpec& w, const Vec3& p1, const Vec3& p2, Vec3& c) {
  const double radius = w.outer_radius;
  double d1, d2;
  const Vec3 a1 = nearPoint(radius, p1, p2, d1);
  const Vec3 a2 = nearPoint(radius, p2, p1, d2);
  bool first;
  if (w.wrap_sign != 0) {
    const bool ok1 = dsign(a1[w.wrap_axis]) == w.wrap_sign;
    const bool ok2 = dsign(a2[w.wrap_axis]) == w.wrap_sign;
    if (ok1 && ok2) {
      first = d1 < d2;
    } else if (ok1 || ok2) {
      first = ok1;
    } else {
      return false;
    }
  } else {
    first = d1 < d2;
  }
  const Vec3& a = first ? a1 : a2;
  const double mag = std::sqrt(a[0] * a[0] + a[1] * a[1]);
  c = Vec3(a[0] * radius / mag, a[1] * radius / mag, 0.0);
  return true;
}

}  // namespace

int wrapTorus(const WrapObjectSpec& w, bool single_wrap, const Vec3& p1, const Vec3& p2,
              WrapResult& out) {
  out = WrapResult();
  // A zero-length segment or one whose nearest point lies on the torus axis has no direction to
  // put the cylinder in (OpenSim computes NaNs there); leave it unwrapped.
  if (!((p2 - p1).normSqr() > 0.0)) return kNoWrap;
  Vec3 c;
  if (!closestCirclePoint(w, p1, p2, c)) return kNoWrap;
  if (!c.isFinite()) return kNoWrap;

  // Cylinder frame (OpenSim's): x from the circle point toward the torus axis, y = -z of the torus,
  // z = x cross y (the circle's tangent); origin at the circle point.
  const Vec3 minus_c = -c;
  const double cn = minus_c.norm();
  const Vec3 cx = cn >= SimTK::Eps ? minus_c / cn : Vec3(0);
  const Vec3 cy(0.0, 0.0, -1.0);
  const Vec3 cz = cx % cy;
  // Rows are the cylinder axes in the torus frame, so this maps torus to cylinder coordinates;
  // built through SimTK::Rotation as OpenSim does (it re-orthonormalizes).
  SimTK::Transform X_CT(
      SimTK::Rotation(SimTK::Mat33(cx[0], cx[1], cx[2], cy[0], cy[1], cy[2], cz[0], cz[1], cz[2])));
  X_CT.setP(X_CT.shiftFrameStationToBase(minus_c));

  WrapObjectSpec cyl;
  cyl.type = WrapType::Cylinder;
  cyl.radius = w.inner_radius;
  cyl.length = 10000.0;
  cyl.wrap_axis = 0;  // "+x": the side facing the torus axis
  cyl.wrap_sign = 1;
  const int code = wrapCylinder(cyl, single_wrap, X_CT.shiftFrameStationToBase(p1),
                                X_CT.shiftFrameStationToBase(p2), out);
  if (code >= kWrapped && out.has_points) {
    out.r1 = X_CT.shiftBaseStationToFrame(out.r1);
    out.r2 = X_CT.shiftBaseStationToFrame(out.r2);
  } else {
    // OpenSim still reports "wrapped", with tangent points never set (NaN in its debug build),
    // so the segment never wins the best-wrap comparison and no wrap points are inserted.
    out = WrapResult();
    out.r1 = out.r2 = Vec3(SimTK::NaN);
  }
  return kWrapped;
}

}  // namespace rtmsk::muscle::detail
