#include "sph_client/case/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "common/format.hpp"
#include "common/input_error.hpp"

namespace wavebroker::sph {

namespace {

// "geometry.walls[1].points: ..." when `what` names a key ("points: ..."), else "...[1]: what".
[[noreturn]] void fail(const Shape2& s, const std::string& what) {
  const auto colon = what.find(": ");
  const bool names_key = colon != std::string::npos &&
                         what.find_first_not_of("abcdefghijklmnopqrstuvwxyz_[]0123456789") == colon;
  throw InputError(s.where + (names_key ? "." : ": ") + what);
}

// Points within `radius` of each other, by hashing into cells of that size.
class PointHash {
 public:
  explicit PointHash(double radius) : r_(radius) {}
  void insert(const Vec<2>& x) {
    cells_[key(cell(x[0]), cell(x[1]))].push_back(x);
  }
  bool any_within(const Vec<2>& x) const {
    const long cx = cell(x[0]), cz = cell(x[1]);
    for (long i = cx - 1; i <= cx + 1; ++i) {
      for (long k = cz - 1; k <= cz + 1; ++k) {
        const auto it = cells_.find(key(i, k));
        if (it == cells_.end()) continue;
        for (const auto& y : it->second) {
          if ((x - y).squaredNorm() < r_ * r_) return true;
        }
      }
    }
    return false;
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v / r_)); }
  static std::int64_t key(long i, long k) {
    return (static_cast<std::int64_t>(i) << 32) ^ static_cast<std::int64_t>(k & 0xffffffffL);
  }
  double r_;
  std::unordered_map<std::int64_t, std::vector<Vec<2>>> cells_;
};

Vec<2> nearest_on_segment(const Vec<2>& a, const Vec<2>& b, const Vec<2>& x) {
  const Vec<2> ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0.0 ? std::clamp((x - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

void check_finite(const Shape2& s, const Vec<2>& x, const char* key) {
  if (!x.allFinite()) fail(s, std::string(key) + ": expected finite coordinates");
}

void check_box(const Shape2& s) {
  check_finite(s, s.lower, "lower");
  check_finite(s, s.upper, "upper");
  if (!(s.upper[0] > s.lower[0] && s.upper[1] > s.lower[1])) {
    fail(s, "upper: expected upper > lower along x and z");
  }
}

void check_points(const Shape2& s, std::size_t at_least) {
  if (s.points.size() < at_least) {
    fail(s, "points: expected at least " + std::to_string(at_least) + " points [[x, z], ...]");
  }
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    check_finite(s, s.points[k], "points");
    const std::size_t next = (k + 1) % s.points.size();
    if (next == 0 && s.kind == Shape2::Kind::line) break;
    if ((s.points[next] - s.points[k]).norm() == 0.0) {
      fail(s, "points[" + std::to_string(k) + "]: repeats the next point (zero-length edge)");
    }
  }
}

// Lattice index range [first, last] of the cell-centred points inside (lo, hi) along one axis.
std::pair<long, long> index_range(double lo, double hi, double origin, double dp) {
  return {static_cast<long>(std::floor((lo - origin) / dp - 0.5)),
          static_cast<long>(std::ceil((hi - origin) / dp - 0.5))};
}

long whole_cells(const Shape2& s, double v, double origin, double dp, const char* key) {
  const double c = (v - origin) / dp;
  const long n = std::lround(c);
  if (!(std::abs(c) < 1e15) || std::abs(c - static_cast<double>(n)) > 1e-6) {
    fail(s, std::string(key) + ": a tank must lie on lattice lines (origin + whole multiples of dp)");
  }
  return n;
}

// Lattice points a shape will cost (for a polygon with more than 100 vertices, its point-in-polygon
// work counts as more points), in double so that nothing overflows before the check.
double estimated_points(const GeometrySpec2& g, const Shape2& s) {
  const auto span = [&](const Vec<2>& lo, const Vec<2>& hi) {
    return ((hi[0] - lo[0]) / g.dp + 2.0) * ((hi[1] - lo[1]) / g.dp + 2.0);
  };
  switch (s.kind) {
    case Shape2::Kind::tank:
      return span(s.lower, s.upper) + 2.0 * s.layers * ((s.upper - s.lower).sum() / g.dp + 4.0 * s.layers);
    case Shape2::Kind::box:
      return span(s.lower, s.upper);
    case Shape2::Kind::polygon: {
      if (s.points.empty()) return 0.0;
      Vec<2> lo = s.points[0], hi = s.points[0];
      for (const auto& p : s.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      const double lattice = span(lo, hi);
      // Each lattice point is tested against every edge: bound that work too (x100).
      return std::max(lattice, lattice * static_cast<double>(s.points.size()) / 100.0);
    }
    case Shape2::Kind::line: {
      double len = 0.0;
      for (std::size_t j = 0; j + 1 < s.points.size(); ++j) len += (s.points[j + 1] - s.points[j]).norm();
      return (len / g.dp + static_cast<double>(s.points.size())) * s.layers;
    }
  }
  return 0.0;
}

struct Candidate {
  Vec<2> x, ghost, velocity;
};

// Every lattice point of the shape (fluid or solid wall), in lattice order.
template <class Inside>
void lattice_points(const GeometrySpec2& g, Vec<2> lo, Vec<2> hi, Inside inside,
                    std::vector<Vec<2>>& out) {
  const auto [i0, i1] = index_range(lo[0], hi[0], g.origin[0], g.dp);
  const auto [k0, k1] = index_range(lo[1], hi[1], g.origin[1], g.dp);
  for (long i = i0; i <= i1; ++i) {
    for (long k = k0; k <= k1; ++k) {
      const Vec<2> x = g.origin + g.dp * Vec<2>(static_cast<double>(i) + 0.5, static_cast<double>(k) + 0.5);
      if (inside(x)) out.push_back(x);
    }
  }
}

std::vector<Vec<2>> box_outline(const Shape2& s) {
  return {s.lower, Vec<2>(s.upper[0], s.lower[1]), s.upper, Vec<2>(s.lower[0], s.upper[1])};
}

std::vector<Candidate> fluid_points(const GeometrySpec2& g, const Shape2& s) {
  std::vector<Vec<2>> pts;
  if (s.kind == Shape2::Kind::box) {
    check_box(s);
    lattice_points(g, s.lower, s.upper, [&](const Vec<2>& x) {
      return x[0] > s.lower[0] && x[0] < s.upper[0] && x[1] > s.lower[1] && x[1] < s.upper[1];
    }, pts);
  } else if (s.kind == Shape2::Kind::polygon) {
    check_points(s, 3);
    Vec<2> lo = s.points[0], hi = s.points[0];
    for (const auto& p : s.points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    lattice_points(g, lo, hi, [&](const Vec<2>& x) { return inside_polygon(s.points, x); }, pts);
  } else {
    fail(s, "shape: a fluid region is a box or a polygon");
  }
  if (!s.velocity.allFinite()) fail(s, "velocity: expected finite numbers");
  std::vector<Candidate> out;
  for (const auto& x : pts) out.push_back({x, Vec<2>::Zero(), s.velocity});
  return out;
}

std::vector<Candidate> wall_points(const GeometrySpec2& g, const Shape2& s) {
  std::vector<Candidate> out;
  const double dp = g.dp;
  if (s.layers < 1) fail(s, "layers: expected at least 1");
  switch (s.kind) {
    case Shape2::Kind::tank: {
      check_box(s);
      const long i0 = whole_cells(s, s.lower[0], g.origin[0], dp, "lower");
      const long i1 = whole_cells(s, s.upper[0], g.origin[0], dp, "upper");
      const long k0 = whole_cells(s, s.lower[1], g.origin[1], dp, "lower");
      const long k1 = whole_cells(s, s.upper[1], g.origin[1], dp, "upper");
      const long L = s.layers;
      for (long i = i0 - L; i < i1 + L; ++i) {
        for (long k = k0 - L; k < k1; ++k) {
          if (i >= i0 && i < i1 && k >= k0) continue;  // inside the tank
          const Vec<2> x = g.origin + dp * Vec<2>(static_cast<double>(i) + 0.5, static_cast<double>(k) + 0.5);
          const Vec<2> c(std::clamp(x[0], s.lower[0], s.upper[0]), std::max(x[1], s.lower[1]));
          out.push_back({x, 2.0 * (c - x), Vec<2>::Zero()});
        }
      }
      break;
    }
    case Shape2::Kind::box:
    case Shape2::Kind::polygon: {
      std::vector<Vec<2>> outline;
      std::vector<Vec<2>> pts;
      if (s.kind == Shape2::Kind::box) {
        check_box(s);
        outline = box_outline(s);
        lattice_points(g, s.lower, s.upper, [&](const Vec<2>& x) {
          return x[0] > s.lower[0] && x[0] < s.upper[0] && x[1] > s.lower[1] && x[1] < s.upper[1];
        }, pts);
      } else {
        check_points(s, 3);
        outline = s.points;
        Vec<2> lo = s.points[0], hi = s.points[0];
        for (const auto& p : s.points) {
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
        lattice_points(g, lo, hi, [&](const Vec<2>& x) { return inside_polygon(s.points, x); }, pts);
      }
      for (const auto& x : pts) {
        out.push_back({x, 2.0 * (nearest_on_polyline(outline, true, x) - x), Vec<2>::Zero()});
      }
      break;
    }
    case Shape2::Kind::line: {
      check_points(s, 2);
      for (std::size_t j = 0; j + 1 < s.points.size(); ++j) {
        const Vec<2> a = s.points[j], b = s.points[j + 1];
        const double len = (b - a).norm();
        const Vec<2> t = (b - a) / len;
        const Vec<2> n = s.left_side ? Vec<2>(-t[1], t[0]) : Vec<2>(t[1], -t[0]);
        const long count = std::max(1L, std::lround(len / dp));
        for (long m = 0; m < count; ++m) {
          const Vec<2> on_line = a + t * ((static_cast<double>(m) + 0.5) * len / static_cast<double>(count));
          for (int k = 0; k < s.layers; ++k) {
            const Vec<2> x = on_line + n * ((k + 0.5) * dp);
            out.push_back({x, 2.0 * (nearest_on_polyline(s.points, false, x) - x), Vec<2>::Zero()});
          }
        }
      }
      break;
    }
  }
  return out;
}

}  // namespace

bool inside_polygon(const std::vector<Vec<2>>& poly, const Vec<2>& x) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec<2>& a = poly[i];
    const Vec<2>& b = poly[j];
    if ((a[1] > x[1]) != (b[1] > x[1])) {
      const double x_cross = a[0] + (x[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x[0] < x_cross) inside = !inside;
    }
  }
  return inside;
}

Vec<2> nearest_on_polyline(const std::vector<Vec<2>>& pts, bool closed, const Vec<2>& x) {
  Vec<2> best = pts.front();
  double best_d2 = std::numeric_limits<double>::infinity();
  const std::size_t segments = closed ? pts.size() : pts.size() - 1;
  for (std::size_t j = 0; j < segments; ++j) {
    const Vec<2> c = nearest_on_segment(pts[j], pts[(j + 1) % pts.size()], x);
    const double d2 = (c - x).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = c;
    }
  }
  return best;
}

namespace {

// The fill's size before anything is filled: every shape and all together under
// kMaxGeometryWork lattice points.
void check_work(const GeometrySpec2& spec) {
  const double dp = spec.dp;
  double work = 0.0;
  for (const auto* list : {&spec.fluid, &spec.walls, &spec.bodies}) {
    for (const auto& s : *list) {
      const double w = estimated_points(spec, s);
      if (!(w <= kMaxGeometryWork)) {
        fail(s, "too large for dp = " + number_text(dp) + " m (about " + number_text(w) +
                    " lattice points; the limit is " + number_text(kMaxGeometryWork) + ")");
      }
      work += w;
    }
  }
  if (!(work <= kMaxGeometryWork)) {
    throw InputError("geometry: the shapes are too large for dp = " + number_text(dp) +
                     " m together (about " + number_text(work) + " lattice points)");
  }
}

// The candidate points of the walls (duplicates within 0.5 dp dropped) and of the bodies (solid
// blocks that must not overlap the walls or each other), all in wall_hash.
struct Solids {
  std::vector<Candidate> walls;
  std::vector<std::vector<Candidate>> bodies;
};

Solids fill_solids(const GeometrySpec2& spec, PointHash& wall_hash, Geometry2& out) {
  Solids sd;
  for (const auto& s : spec.walls) {
    for (const auto& c : wall_points(spec, s)) {
      if (wall_hash.any_within(c.x)) {
        ++out.walls_dropped_as_duplicates;
        continue;
      }
      wall_hash.insert(c.x);
      sd.walls.push_back(c);
    }
  }
  for (const auto& s : spec.bodies) {
    if (s.kind != Shape2::Kind::box && s.kind != Shape2::Kind::polygon) {
      fail(s, "shape: a body is a box or a polygon");
    }
    sd.bodies.push_back(wall_points(spec, s));
    if (sd.bodies.back().empty()) fail(s, "no lattice point inside at this dp");
    for (const auto& c : sd.bodies.back()) {
      if (wall_hash.any_within(c.x)) {
        fail(s, "overlaps a wall or another body (at x = " + number_text(c.x[0]) +
                    " m, z = " + number_text(c.x[1]) + " m)");
      }
    }
    for (const auto& c : sd.bodies.back()) wall_hash.insert(c.x);
  }
  // A ghost node that falls on another wall particle (a block standing on the tank floor, two
  // walls meeting) has no fluid to extrapolate from: that particle keeps plain DBC (ghost 0).
  const auto check_ghost = [&](Candidate& c) {
    if (c.ghost.squaredNorm() > 0.0 && wall_hash.any_within(c.x + c.ghost)) {
      c.ghost.setZero();
      ++out.ghosts_inside_walls;
    }
  };
  for (auto& c : sd.walls) check_ghost(c);
  for (auto& b : sd.bodies) {
    for (auto& c : b) check_ghost(c);
  }
  return sd;
}

// True for a point on the wall side of a line wall, across from its nearest segment.
bool behind_a_line(const GeometrySpec2& spec, const Vec<2>& x) {
  for (const auto& s : spec.walls) {
    if (s.kind != Shape2::Kind::line) continue;
    for (std::size_t j = 0; j + 1 < s.points.size(); ++j) {
      const Vec<2> a = s.points[j], b = s.points[j + 1];
      const Vec<2> t = (b - a).normalized();
      const Vec<2> n = s.left_side ? Vec<2>(-t[1], t[0]) : Vec<2>(t[1], -t[0]);
      const double along = (x - a).dot(t);
      if (along <= 0.0 || along >= (b - a).norm()) continue;  // not across from this segment
      if ((x - a).dot(n) > 0.0 &&
          (nearest_on_polyline(s.points, false, x) - nearest_on_segment(a, b, x)).norm() < 1e-12) {
        return true;
      }
    }
  }
  return false;
}

// The fluid's candidate points: those of every fluid shape (once), less those within 0.75 dp of
// a wall or body particle and those behind a line wall.
std::vector<Candidate> fill_fluid(const GeometrySpec2& spec, const Solids& sd, Geometry2& out) {
  PointHash near_wall(0.75 * spec.dp);
  for (const auto& c : sd.walls) near_wall.insert(c.x);
  for (const auto& b : sd.bodies) {
    for (const auto& c : b) near_wall.insert(c.x);
  }
  std::vector<Candidate> fluid;
  PointHash fluid_hash(0.5 * spec.dp);
  for (const auto& s : spec.fluid) {
    for (const auto& c : fluid_points(spec, s)) {
      if (fluid_hash.any_within(c.x)) continue;  // in an earlier fluid shape too
      fluid_hash.insert(c.x);
      if (near_wall.any_within(c.x) || behind_a_line(spec, c.x)) {
        ++out.fluid_dropped_near_walls;
        continue;
      }
      fluid.push_back(c);
    }
  }
  if (fluid.empty()) {
    throw InputError("geometry.fluid: no fluid particle left (regions empty at this dp, or inside walls)");
  }
  return fluid;
}

// The particles, densities hydrostatic below the top of each lattice column's fluid: fluid, then
// walls (the top of the nearest column with fluid within wall_column_reach), then each body (the
// highest top over its columns and wall_column_reach beyond: the columns under a floating body
// end at its bottom, those beside it at the water level).
void add_particles(const GeometrySpec2& spec, const std::vector<Candidate>& fluid,
                   const Solids& sd, Geometry2& out) {
  const double dp = spec.dp;
  const auto column = [&](double x) { return static_cast<long>(std::floor((x - spec.origin[0]) / dp)); };
  std::unordered_map<long, double> top;
  for (const auto& c : fluid) {
    auto [it, fresh] = top.try_emplace(column(c.x[0]), c.x[1] + 0.5 * dp);
    if (!fresh) it->second = std::max(it->second, c.x[1] + 0.5 * dp);
  }
  const double m = spec.eos.rho0 * dp * dp;
  const auto density = [&](double z_s, double z) {
    return z_s > z ? hydrostatic_density(spec.eos, spec.g, z_s - z) : spec.eos.rho0;
  };
  for (const auto& c : fluid) {
    out.particles.add(c.x, c.velocity, density(top.at(column(c.x[0])), c.x[1]), m, ParticleKind::fluid);
  }
  const auto add_wall = [&](const Candidate& c, double z_s) {
    out.particles.add(c.x, Vec<2>::Zero(), density(z_s, c.x[1]), m, ParticleKind::wall, c.ghost);
  };
  for (const auto& c : sd.walls) {
    const long col = column(c.x[0]);
    double z_s = -std::numeric_limits<double>::infinity();
    for (long d = 0; d <= spec.wall_column_reach; ++d) {
      const auto l = top.find(col - d), r = top.find(col + d);
      if (l != top.end()) z_s = std::max(z_s, l->second);
      if (r != top.end()) z_s = std::max(z_s, r->second);
      if (std::isfinite(z_s)) break;
    }
    add_wall(c, z_s);
  }
  for (const auto& b : sd.bodies) {
    long c0 = column(b.front().x[0]), c1 = c0;
    for (const auto& c : b) {
      c0 = std::min(c0, column(c.x[0]));
      c1 = std::max(c1, column(c.x[0]));
    }
    double z_s = -std::numeric_limits<double>::infinity();
    for (long col = c0 - spec.wall_column_reach; col <= c1 + spec.wall_column_reach; ++col) {
      const auto it = top.find(col);
      if (it != top.end()) z_s = std::max(z_s, it->second);
    }
    out.body_members.emplace_back();
    for (const auto& c : b) {
      out.body_members.back().push_back(out.particles.size());
      add_wall(c, z_s);
    }
    out.body_count += b.size();
  }
}

}  // namespace

Geometry2 fill_geometry(const GeometrySpec2& spec) {
  if (!(spec.dp > 0.0 && std::isfinite(spec.dp))) throw InputError("dp: expected a positive number [m]");
  if (!spec.origin.allFinite()) throw InputError("geometry.origin: expected finite coordinates");
  if (spec.fluid.empty()) throw InputError("geometry.fluid: expected at least one fluid region");
  check_work(spec);
  Geometry2 out;
  PointHash wall_hash(0.5 * spec.dp);
  const Solids sd = fill_solids(spec, wall_hash, out);  // walls first: they decide which fluid stays
  const std::vector<Candidate> fluid = fill_fluid(spec, sd, out);
  add_particles(spec, fluid, sd, out);
  out.fluid_count = fluid.size();
  out.wall_count = sd.walls.size();
  out.lower = out.upper = out.particles.pos.front();
  for (const auto& x : out.particles.pos) {
    out.lower = out.lower.cwiseMin(x);
    out.upper = out.upper.cwiseMax(x);
  }
  return out;
}

}  // namespace wavebroker::sph
