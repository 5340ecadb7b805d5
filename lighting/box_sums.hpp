#pragma once
// Sums over many pixel boxes, asked of rectangles whose sides lie on a set of
// cut coordinates: the weights of the boxes that meet one and the pixels they
// cover in it, each in O(1) once the boxes are added (tiling: docs/planner.md,
// "Tiles"). Integers, so the same as the boxes met one by one.
#include <cstdint>
#include <vector>

#include "model/camera.hpp"

namespace lucent::render {

class BoxSums {
 public:
  // Cuts sorted ascending, the first and last the bounds' edges on that
  // axis; every box added lies within the bounds. Clears what was added.
  void reset(const std::vector<int>& cuts_x, const std::vector<int>& cuts_y);
  void add(const PixelBox& box, int weight);
  // After the last add, before the first query.
  void finish();

  // A rectangle [cuts_x[j0], cuts_x[j1]) x [cuts_y[l0], cuts_y[l1]).
  struct Cell {
    int j0 = 0, j1 = 0, l0 = 0, l1 = 0;
  };
  // The summed weights of the (non-empty) boxes that meet it.
  std::int64_t weightMeeting(const Cell& c) const;
  // The pixels the boxes cover in it, summed over boxes.
  std::int64_t pixelsCovered(const Cell& c) const;

  // The index of the last cut at or below pixel coordinate p (bounds' edges
  // included): the cell column holding pixel p, or p's index where p is a cut.
  int cutAtOrBelowX(int p) const { return at_or_below_x_[std::size_t(p - x0_)]; }
  int cutAtOrBelowY(int p) const { return at_or_below_y_[std::size_t(p - y0_)]; }
  int cutsX() const { return nx_; }
  int cutsY() const { return ny_; }

 private:
  // [j][l][table]: the sum of what was added at (j', l') <= (j, l). The
  // tables of one cell side by side: a box's corner adds to four of them.
  enum Table { kT1, kT2, kT3, kT4, kS, kSp, kSq, kSpq, kTables };
  std::int64_t* cell(int j, int l) { return &sums_[(std::size_t(j) * ny_ + l) * kTables]; }
  std::int64_t& at(int table, int j, int l) { return cell(j, l)[table]; }
  std::int64_t at(int table, int j, int l) const { return sums_[(std::size_t(j) * ny_ + l) * kTables + table]; }
  std::int64_t coveredBelow(int j, int l) const;
  std::vector<int> cuts_x_, cuts_y_;
  std::vector<int> at_or_below_x_, at_or_above_x_, at_or_below_y_, at_or_above_y_;
  std::vector<std::int64_t> sums_;
  int x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;
};

}  // namespace lucent::render
