#include "lighting/light_shapes_math.hpp"

#include <algorithm>
#include <cmath>

namespace lucent::render {

namespace {

double cookieScale(double cutoff_deg, int size) {
  // The cone's edge (tan(cutoff) in projected units) at texture radius
  // cookieEdge(size).
  return cookieEdge(size) / std::tan(glm::radians(cutoff_deg));
}

}  // namespace

bool projectable(const Light& light) {
  return light.type == LightType::spot && light.cutoff_deg > 0 && light.cutoff_deg <= kMaxCookieCutoffDeg;
}

glm::dmat4 spotProjector(const Light& light, const glm::dvec3& L, int cookie_size) {
  const glm::dvec3 D = glm::normalize(light.direction);
  const glm::dvec3 a = std::abs(D.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(D, a));
  const glm::dvec3 e2 = glm::cross(D, e1);
  // The light's view: x, y across the axis, z along it (in front: z > 0).
  glm::dmat4 view(1.0);
  for (int c = 0; c < 3; ++c) {
    view[c][0] = e1[c], view[c][1] = e2[c], view[c][2] = D[c];
  }
  view[3] = glm::dvec4(-glm::dot(e1, L), -glm::dot(e2, L), -glm::dot(D, L), 1);
  // Projection: (x, y, 0, z), so that x / w and y / w are the tangents.
  glm::dmat4 proj(0.0);
  proj[0][0] = 1, proj[1][1] = 1, proj[2][3] = 1;
  // Scale and bias into the cookie: s = k x / w + 0.5.
  const double k = cookieScale(light.cutoff_deg, cookie_size);
  // Acting on (x, y, 0, w): the bias adds 0.5 w to s and t, q stays w.
  glm::dmat4 bias(0.0);
  bias[0][0] = k, bias[1][1] = k, bias[3][0] = 0.5, bias[3][1] = 0.5, bias[3][3] = 1;
  return bias * proj * view;
}

std::vector<float> generateCookie(double exponent, double cutoff_deg, int size) {
  const int m = quadrantSide(size);
  std::vector<float> out(std::size_t(m) * m, 0.f);
  const double k = cookieScale(cutoff_deg, size);
  for (int j = m; j < size - 1; ++j)
    for (int i = m; i < size - 1; ++i) {
      const double s = ((i + 0.5) / size - 0.5) / k, t = ((j + 0.5) / size - 0.5) / k;
      const double c = 1.0 / std::sqrt(1.0 + s * s + t * t);  // cos of the angle off the axis
      out[std::size_t(j - m) * m + (i - m)] = float(exponent == 0 ? 1.0 : std::pow(c, exponent));
    }
  return out;
}

bool coneMeetsSphere(const Light& light, const glm::dvec3& L, const glm::dvec3& centre, double radius) {
  const glm::dvec3 w = centre - L;
  const double dist = glm::length(w);
  if (!(dist > radius)) return true;
  const double alpha = std::acos(std::clamp(glm::dot(glm::normalize(light.direction), w) / dist, -1.0, 1.0));
  const double beta = std::asin(std::clamp(radius / dist, 0.0, 1.0));
  return alpha - beta <= glm::radians(light.cutoff_deg);
}

bool coneMeetsQuad(const Light& light, const glm::dvec3& L, const Quad& q) {
  const glm::dvec3 D = glm::normalize(light.direction);
  const double c = std::cos(glm::radians(light.cutoff_deg)), c2 = c * c;
  const glm::dvec3 corners[4] = {q.origin, q.origin + q.u, q.origin + q.u + q.v, q.origin + q.v};
  const auto inside = [&](const glm::dvec3& w) { return glm::dot(w, D) >= glm::length(w) * c; };
  for (const glm::dvec3& p : corners)
    if (inside(p - L)) return true;
  // The axis through the quad.
  const glm::dvec3 n = glm::cross(q.u, q.v);
  const double along = glm::dot(n, D);
  if (along != 0) {
    const double t = glm::dot(n, q.origin - L) / along;
    if (t > 0) {
      const glm::dvec2 ab = paramsOf(q, quadParams(q), L + t * D);
      if (ab.x >= 0 && ab.x <= 1 && ab.y >= 0 && ab.y <= 1) return true;
    }
  }
  // An edge across the cone's surface: (w.D)^2 = c^2 |w|^2 with w.D >= 0,
  // w = w0 + t e, a quadratic in t.
  for (int i = 0; i < 4; ++i) {
    const glm::dvec3 w0 = corners[i] - L, e = corners[(i + 1) % 4] - corners[i];
    const double wd = glm::dot(w0, D), ed = glm::dot(e, D);
    const double A = ed * ed - c2 * glm::dot(e, e), B = 2 * (wd * ed - c2 * glm::dot(w0, e));
    const double C = wd * wd - c2 * glm::dot(w0, w0);
    double roots[2];
    int count = 0;
    if (std::abs(A) < 1e-12) {
      if (B != 0) roots[count++] = -C / B;
    } else if (const double disc = B * B - 4 * A * C; disc >= 0) {
      roots[count++] = (-B - std::sqrt(disc)) / (2 * A);
      roots[count++] = (-B + std::sqrt(disc)) / (2 * A);
    }
    for (int k = 0; k < count; ++k)
      if (roots[k] >= 0 && roots[k] <= 1 && wd + roots[k] * ed >= 0) return true;
  }
  return false;
}

double radialExtent(double reach) { return std::exp2(std::ceil(8 * std::log2(reach)) / 8); }

double radialScale(const glm::dvec3& k, double R, int size) {
  return k.x > 0 ? k.x : attenuationAt(k, R * std::sqrt(0.5 / size));
}

std::vector<float> generateRadialTable(const glm::dvec3& k, double R, int size) {
  std::vector<float> out(size, 0.f);
  const double A = radialScale(k, R, size);
  for (int j = 0; j < size - 1; ++j) {
    const double att = attenuationAt(k, R * std::sqrt((j + 0.5) / size));
    out[j] = float(att > 0 ? std::min(1.0, A / att) : 1.0);
  }
  return out;
}

std::vector<float> generateFalloffVolume(const glm::dvec3& k, double R, int size) {
  std::vector<float> out(std::size_t(size) * size * size, 0.f);
  const double A = radialScale(k, R, size * size);
  const auto at = [&](int i) { return 2.0 * (i + 0.5) / size - 1.0; };
  for (int z = 1; z < size - 1; ++z)
    for (int y = 1; y < size - 1; ++y)
      for (int x = 1; x < size - 1; ++x) {
        const double r = std::sqrt(at(x) * at(x) + at(y) * at(y) + at(z) * at(z));
        if (r >= 1) continue;
        const double att = attenuationAt(k, R * r);
        out[(std::size_t(z) * size + y) * size + x] = float(att > 0 ? std::min(1.0, A / att) : 1.0);
      }
  return out;
}

double radialTableError(const glm::dvec3& k, double R, int size, double d_lo, double d_hi) {
  // The table's texels as generateRadialTable makes them, computed where
  // needed: the planner calls this per (curved piece, light) each frame.
  const double A = radialScale(k, R, size);
  const auto texel = [&](int j) {
    if (j >= size - 1) return 0.0;
    const double att = attenuationAt(k, R * std::sqrt((j + 0.5) / size));
    return att > 0 ? std::min(1.0, A / att) : 1.0;
  };
  const auto lerp = [&](double x) {
    const double f = std::clamp(x * size - 0.5, 0.0, size - 1.0);
    const int j = std::min(int(f), size - 2);
    const double w = f - j;
    return (texel(j) * (1 - w) + texel(j + 1) * w) / A;
  };
  const double x_lo = std::clamp(d_lo / R, 0.0, 1.0), x_hi = std::clamp(d_hi / R, 0.0, 1.0);
  double worst = 0;
  constexpr int kSamples = 64;
  for (int i = 0; i <= kSamples; ++i) {
    const double r = x_lo + (x_hi - x_lo) * i / kSamples;
    // Midway between texel centres, where linear filtering errs most.
    const double x = std::min((std::floor(r * r * size) + 1.0) / size, 1.0);
    const double att = attenuationAt(k, R * std::sqrt(x));
    if (att > 0 && x < 1) worst = std::max(worst, std::abs(lerp(x) - 1.0 / att));
  }
  return worst;
}

double volumeError(const glm::dvec3& k, double R, int size, double d_lo, double d_hi) {
  const double A = radialScale(k, R, size * size);
  const auto voxel = [&](int x, int y, int z) {
    if (x <= 0 || y <= 0 || z <= 0 || x >= size - 1 || y >= size - 1 || z >= size - 1) return 0.0;
    const auto at = [&](int i) { return 2.0 * (i + 0.5) / size - 1.0; };
    const double r = std::sqrt(at(x) * at(x) + at(y) * at(y) + at(z) * at(z));
    if (r >= 1) return 0.0;
    const double att = attenuationAt(k, R * r);
    return att > 0 ? std::min(1.0, A / att) : 1.0;
  };
  const auto trilinear = [&](glm::dvec3 v) {
    const glm::dvec3 f = (v * 0.5 + 0.5) * double(size) - 0.5;
    const glm::ivec3 i = glm::ivec3(glm::floor(f));
    const glm::dvec3 w = f - glm::dvec3(i);
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
      const int dx = c & 1, dy = (c >> 1) & 1, dz = c >> 2;
      sum += (dx ? w.x : 1 - w.x) * (dy ? w.y : 1 - w.y) * (dz ? w.z : 1 - w.z) * voxel(i.x + dx, i.y + dy, i.z + dz);
    }
    return sum / A;
  };
  const glm::dvec3 dirs[] = {glm::normalize(glm::dvec3(1, 0.13, 0.07)), glm::normalize(glm::dvec3(1, 1, 0.05)),
                             glm::normalize(glm::dvec3(1, 1, 1)), glm::normalize(glm::dvec3(-0.3, 1, -0.6))};
  const double r_lo = std::clamp(d_lo / R, 0.0, 1.0), r_hi = std::clamp(d_hi / R, 0.0, 1.0);
  double worst = 0;
  constexpr int kSamples = 24;
  for (const glm::dvec3& dir : dirs)
    for (int i = 0; i <= kSamples; ++i) {
      const double r = r_lo + (r_hi - r_lo) * i / kSamples;
      const double att = attenuationAt(k, R * r);
      if (att > 0 && r < 1 - 2.0 / size) worst = std::max(worst, std::abs(trilinear(dir * r) - 1.0 / att));
    }
  return worst;
}

}  // namespace lucent::render
