#include "hal/fake/geometry.hpp"

#include <algorithm>

namespace taskrec::hal::sim {

Frame3 rotation_yz(float tilt, float yaw) {
  const float ct = std::cos(tilt), st = std::sin(tilt), cy = std::cos(yaw), sy = std::sin(yaw);
  // R = Rz(yaw) * Ry(tilt)
  Frame3 f;
  f.ax = {cy * ct, sy * ct, -st};
  f.ay = {-sy, cy, 0};
  f.az = {cy * st, sy * st, ct};
  return f;
}

float Shape::bound_radius() const {
  switch (kind) {
    case ShapeKind::kCapsule: return 0.5f * norm(end - centre) + half.x;
    case ShapeKind::kCylinder: return std::sqrt(half.x * half.x + half.z * half.z);
    default: return norm(half);
  }
}

namespace {

// Smallest root of a t^2 + 2 b t + c = 0 in (eps, t_max).
bool smallest_root(float a, float b, float c, float t_max, float& t) {
  const float disc = b * b - a * c;
  if (disc < 0 || a <= 0) return false;
  const float s = std::sqrt(disc);
  float r = (-b - s) / a;
  if (r <= 1e-4f) r = (-b + s) / a;
  if (r <= 1e-4f || r >= t_max) return false;
  t = r;
  return true;
}

bool hit_sphere(Vec3 c, float r, Vec3 o, Vec3 d, float t_max, float& t, Vec3& n) {
  const Vec3 oc = o - c;
  if (!smallest_root(dot(d, d), dot(oc, d), dot(oc, oc) - r * r, t_max, t)) return false;
  n = normalized(o + d * t - c);
  return true;
}

}  // namespace

bool intersect(const Shape& s, Vec3 o, Vec3 d, float t_max, float& t, Vec3& normal) {
  switch (s.kind) {
    case ShapeKind::kBox: {
      const Vec3 lo = s.axes.to_local(o - s.centre), ld = s.axes.to_local(d);
      float t0 = 1e-4f, t1 = t_max;
      int axis = -1;
      float sign = 1;
      const float* po = &lo.x;
      const float* pd = &ld.x;
      const float* h = &s.half.x;
      for (int k = 0; k < 3; ++k) {
        if (std::fabs(pd[k]) < 1e-9f) {
          if (po[k] < -h[k] || po[k] > h[k]) return false;
          continue;
        }
        const float inv = 1.0f / pd[k];
        float a = (-h[k] - po[k]) * inv, b = (h[k] - po[k]) * inv;
        float sg = -1;
        if (a > b) {
          std::swap(a, b);
          sg = 1;
        }
        if (a > t0) {
          t0 = a;
          axis = k;
          sign = sg;
        }
        t1 = std::min(t1, b);
        if (t0 > t1) return false;
      }
      if (axis < 0) return false;  // the ray starts inside
      t = t0;
      Vec3 ln{0, 0, 0};
      (&ln.x)[axis] = sign;
      normal = s.axes.to_world(ln);
      return true;
    }
    case ShapeKind::kEllipsoid: {
      const Vec3 lo = s.axes.to_local(o - s.centre), ld = s.axes.to_local(d);
      const Vec3 so{lo.x / s.half.x, lo.y / s.half.y, lo.z / s.half.z};
      const Vec3 sd{ld.x / s.half.x, ld.y / s.half.y, ld.z / s.half.z};
      if (!smallest_root(dot(sd, sd), dot(so, sd), dot(so, so) - 1.0f, t_max, t)) return false;
      const Vec3 p = lo + ld * t;
      normal = normalized(s.axes.to_world(
          {p.x / (s.half.x * s.half.x), p.y / (s.half.y * s.half.y), p.z / (s.half.z * s.half.z)}));
      return true;
    }
    case ShapeKind::kCylinder: {
      const Vec3 lo = s.axes.to_local(o - s.centre), ld = s.axes.to_local(d);
      const float r = s.half.x, hz = s.half.z;
      bool found = false;
      float best = t_max;
      Vec3 ln;
      float tc = 0;
      if (smallest_root(ld.x * ld.x + ld.y * ld.y, lo.x * ld.x + lo.y * ld.y, lo.x * lo.x + lo.y * lo.y - r * r,
                        best, tc)) {
        const float z = lo.z + ld.z * tc;
        if (z >= -hz && z <= hz) {
          best = tc;
          found = true;
          ln = {lo.x + ld.x * tc, lo.y + ld.y * tc, 0};
        }
      }
      if (std::fabs(ld.z) > 1e-9f) {
        for (float cap : {-hz, hz}) {
          const float tcap = (cap - lo.z) / ld.z;
          if (tcap <= 1e-4f || tcap >= best) continue;
          const float x = lo.x + ld.x * tcap, y = lo.y + ld.y * tcap;
          if (x * x + y * y <= r * r) {
            best = tcap;
            found = true;
            ln = {0, 0, cap > 0 ? 1.0f : -1.0f};
          }
        }
      }
      if (!found) return false;
      t = best;
      normal = normalized(s.axes.to_world(ln));
      return true;
    }
    case ShapeKind::kCapsule: {
      // Every point of the capsule is inside the infinite cylinder around its axis, and the ray enters that
      // cylinder once: if the entry lies between the ends it is the hit; before end a only sphere a can be
      // hit, past end b only sphere b; a ray that misses the cylinder misses the capsule.
      const float r = s.half.x;
      const Vec3 ab = s.end - s.centre;
      const float len2 = dot(ab, ab);
      if (len2 < 1e-12f) return hit_sphere(s.centre, r, o, d, t_max, t, normal);
      const Vec3 ao = o - s.centre;
      const float dab = dot(d, ab) / len2, aoab = dot(ao, ab) / len2;
      const Vec3 dp = d - ab * dab, op = ao - ab * aoab;
      const float a = dot(dp, dp), b = dot(op, dp), c = dot(op, op) - r * r;
      const float disc = b * b - a * c;
      if (disc < 0 || a <= 0) return false;
      const float th = (-b - std::sqrt(disc)) / a;
      const float m = aoab + dab * th;
      if (m >= 0 && m <= 1) {
        if (th <= 1e-4f || th >= t_max) return false;
        t = th;
        normal = normalized(op + dp * th);
        return true;
      }
      return hit_sphere(m < 0 ? s.centre : s.end, r, o, d, t_max, t, normal);
    }
  }
  return false;
}

}  // namespace taskrec::hal::sim
