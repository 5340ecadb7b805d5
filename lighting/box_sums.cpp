#include "lighting/box_sums.hpp"

// With X, Y cut coordinates, a box [x0, x1) x [y0, y1) meets [X0, X1) x
// [Y0, Y1) when x0 < X1, y0 < Y1, x1 > X0 and y1 > Y0. Those with x0 < X1
// and y0 < Y1, less those with x1 <= X0 (then x0 < X1) or y1 <= Y0, are
//   met = T1(X1, Y1) - T2(X0, Y1) - T3(X1, Y0) + T4(X0, Y0),
// T1 summing [x0 < X][y0 < Y], T2 [x1 <= X][y0 < Y], T3 [x0 < X][y1 <= Y],
// T4 [x1 <= X][y1 <= Y]. A box's pixels below X and Y are
// (r(X - x0) - r(X - x1)) (r(Y - y0) - r(Y - y1)), r(t) = max(t, 0): over
// its corners (p, q) with signs s (+ - - +), s (X - p)(Y - q) where p < X
// and q < Y. Summed over boxes, F(X, Y) = X Y S - X Sq - Y Sp + Spq, with
// S, Sp, Sq, Spq the sums of s, s p, s q, s p q over the corners below X
// and Y, and a rectangle's pixels F(X1, Y1) - F(X0, Y1) - F(X1, Y0) + F(X0, Y0).

namespace lucent::render {

namespace {

// For each pixel p in [cuts.front(), cuts.back()]: the index of the last
// cut <= p and of the first >= p.
void placeCuts(const std::vector<int>& cuts, std::vector<int>& at_or_below, std::vector<int>& at_or_above) {
  const int lo = cuts.front(), hi = cuts.back();
  at_or_below.resize(std::size_t(hi - lo + 1));
  at_or_above.resize(std::size_t(hi - lo + 1));
  std::size_t k = 0;
  for (int p = lo; p <= hi; ++p) {
    while (k + 1 < cuts.size() && cuts[k + 1] <= p) ++k;
    at_or_below[std::size_t(p - lo)] = int(k);
    at_or_above[std::size_t(p - lo)] = cuts[k] == p ? int(k) : int(k + 1);
  }
}

}  // namespace

void BoxSums::reset(const std::vector<int>& cuts_x, const std::vector<int>& cuts_y) {
  cuts_x_ = cuts_x, cuts_y_ = cuts_y;
  x0_ = cuts_x.front(), y0_ = cuts_y.front();
  nx_ = int(cuts_x.size()), ny_ = int(cuts_y.size());
  placeCuts(cuts_x_, at_or_below_x_, at_or_above_x_);
  placeCuts(cuts_y_, at_or_below_y_, at_or_above_y_);
  sums_.assign(std::size_t(nx_) * std::size_t(ny_) * kTables, 0);
}

void BoxSums::add(const PixelBox& b, int weight) {
  if (b.empty()) return;
  // [x0 < cut j] from j = below(x0) + 1 on; [x1 <= cut j] from above(x1) on.
  const int jx0 = cutAtOrBelowX(b.x0) + 1, jy0 = cutAtOrBelowY(b.y0) + 1;
  const int jx1 = at_or_above_x_[std::size_t(b.x1 - x0_)], jy1 = at_or_above_y_[std::size_t(b.y1 - y0_)];
  at(kT1, jx0, jy0) += weight;
  at(kT2, jx1, jy0) += weight;
  at(kT3, jx0, jy1) += weight;
  at(kT4, jx1, jy1) += weight;
  // A corner is below cut j from j = below(p) + 1 on (never where that is
  // past the last cut).
  const int js[2] = {jx0, cutAtOrBelowX(b.x1) + 1}, ls[2] = {jy0, cutAtOrBelowY(b.y1) + 1};
  const std::int64_t px[2] = {b.x0, b.x1}, py[2] = {b.y0, b.y1};
  for (int u = 0; u < 2; ++u) {
    if (js[u] >= nx_) continue;
    for (int v = 0; v < 2; ++v) {
      if (ls[v] >= ny_) continue;
      const std::int64_t sign = u == v ? 1 : -1, p = px[u], q = py[v];
      std::int64_t* sums = cell(js[u], ls[v]);
      sums[kS] += sign;
      sums[kSp] += sign * p;
      sums[kSq] += sign * q;
      sums[kSpq] += sign * p * q;
    }
  }
}

void BoxSums::finish() {
  for (int t = 0; t < kTables; ++t)
    for (int j = 0; j < nx_; ++j)
      for (int l = 0; l < ny_; ++l) {
        std::int64_t v = at(t, j, l);
        if (j > 0) v += at(t, j - 1, l);
        if (l > 0) v += at(t, j, l - 1);
        if (j > 0 && l > 0) v -= at(t, j - 1, l - 1);
        at(t, j, l) = v;
      }
}

std::int64_t BoxSums::weightMeeting(const Cell& c) const {
  return at(kT1, c.j1, c.l1) - at(kT2, c.j0, c.l1) - at(kT3, c.j1, c.l0) + at(kT4, c.j0, c.l0);
}

std::int64_t BoxSums::coveredBelow(int j, int l) const {
  const std::int64_t X = cuts_x_[std::size_t(j)], Y = cuts_y_[std::size_t(l)];
  return X * Y * at(kS, j, l) - X * at(kSq, j, l) - Y * at(kSp, j, l) + at(kSpq, j, l);
}

std::int64_t BoxSums::pixelsCovered(const Cell& c) const {
  return coveredBelow(c.j1, c.l1) - coveredBelow(c.j0, c.l1) - coveredBelow(c.j1, c.l0) + coveredBelow(c.j0, c.l0);
}

}  // namespace lucent::render
