#pragma once
// The horizontal 1-sigma error ellipse of a position: {x : x^T P^-1 x = 1} around (north, east), P the
// 2x2 covariance from the two sigmas and their correlation. On a loop it is long and thin (heading
// drives the error across the track), which two separate +-1 sigma bands do not show.

#include <QPolygonF>
#include <cmath>

namespace sd::ui {

// Closed polygon of `points` + 1 vertices as (east, north) [m]; empty when a sigma is not a positive
// number. x = centre + L (cos t, sin t) with L the Cholesky factor of P: north = sn cos t,
// east = se (rho cos t + sqrt(1 - rho^2) sin t).
inline QPolygonF errorEllipse(double north_m, double east_m, double sigma_n_m, double sigma_e_m, double rho,
                              int points = 48) {
  QPolygonF out;
  if (!(sigma_n_m > 0.0) || !(sigma_e_m > 0.0) || !std::isfinite(sigma_n_m) || !std::isfinite(sigma_e_m)) return out;
  if (!std::isfinite(rho)) rho = 0.0;
  rho = std::fmax(-1.0, std::fmin(1.0, rho));
  const double s = std::sqrt(1.0 - rho * rho);
  out.reserve(points + 1);
  for (int i = 0; i <= points; ++i) {
    const double t = 2.0 * M_PI * i / points;
    const double c = std::cos(t), sn = std::sin(t);
    out.append(QPointF(east_m + sigma_e_m * (rho * c + s * sn), north_m + sigma_n_m * c));
  }
  return out;
}

}  // namespace sd::ui
