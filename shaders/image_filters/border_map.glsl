// Where index j of a line of length L reads from under pc.border (0 zero, 1 replicate,
// 2 reflect-101 as cv::borderInterpolate), -1 for a zero border outside, for j within L - 1
// of the line (one fold; the host sends wider filters to filter1d.comp). Selects only, no
// loops or divisions: llvmpipe runs both sides of a branch and a loop at least once for every
// lane, and divides lane by lane.
int border_map(int j, int L) {
  const int reflected = L == 1 ? 0 : (j < 0 ? -j : 2 * L - 2 - j);
  const int mapped = pc.border == 0u ? -1 : (pc.border == 1u ? clamp(j, 0, L - 1) : reflected);
  return j >= 0 && j < L ? j : mapped;
}
