cdr:
- plus: reshape(-2, 2)
  why: numpy reads any negative size as "infer", as it does -1.
- plus: -(len(head) + 4) % 4
  why: adding 8 instead of subtracting 4 changes the value by 8, a multiple of 4.
- plus: -(len(head) + 4) % 8
  why: the same modulo 8.
- plus: +(len(head) - 4) % 8
  why: at this point len(head) − 4 = 16 + the padded frame id, a multiple of 4, so ±x mod 8 agree.
- plus: -(offset + 4) % 4
  why: as in the writer, a difference of 8.
- plus: -(offset + 4) % 8
  why: as in the writer, modulo 8.
- plus: +(offset - 4) % 8
  why: offset − 4 is a multiple of 4 here, as in the writer.
- plus: xy.reshape(-2, 2)
  why: numpy reads any negative size as "infer".
clusters:
- plus: xmin, ymin = xy[0, 1], xy[0, 1]
  why: the start value; the loop from i = 0 takes the minimum over every point anyway.
- plus: 4097)
  why: the cap on cells per axis only bounds memory; any cap gives the same pairs.
- plus: ), 2)
  why: 'at least two cells instead of one per axis: cells stay at least one link radius wide.'
- plus: start = np.zeros(nx * ny + 2
  why: one unused slot at the end of the cell index.
- plus: max(cx - 2, 0)
  why: searching a wider ring of cells finds the same pairs (cells are at least one radius).
- plus: min(cx + 3, nx)
  why: as above.
- plus: max(cy - 2, 0)
  why: as above.
- plus: min(cy + 3, ny)
  why: as above.
- plus: 'if j < i:'
  why: 'j == i is a tracer with itself: a union with itself changes nothing.'
- plus: remap = np.full(n, -2
  why: any negative marks "not yet numbered".
- plus: reshape(-2, 2)
  why: numpy reads any negative size as "infer".
- plus: (xmax - xmin) * radius
  why: a different number of cells per axis; cell_x = max(span / nx, radius) keeps each cell at least
    one radius wide, so the same pairs are found.
- plus: (ymax - ymin) * radius
  why: as above.
- plus: (xmax + xmin) / radius
  why: as above (the count of cells only).
- plus: (ymax + ymin) / radius
  why: as above.
- plus: cell_x = max((xmax - xmin) * nx, radius)
  why: larger cells (clipped into the last one) hold the same pairs in the 3 × 3 search.
- plus: cell_y = max((ymax - ymin) * ny, radius)
  why: as above.
- plus: cell_x = max((xmax + xmin) / nx, radius)
  why: as above, larger or equal cells.
- plus: cell_y = max((ymax + ymin) / ny, radius)
  why: as above.
- plus: xmax = max(xmax, xy[i, 1])
  why: 'a wrong extent only changes the grid: cell indices are clipped into the last cell and each cell
    stays at least one radius wide, so the 3 × 3 search still sees every pair (the offset strips of test_agrees_with_scipy
    exercise it).'
growth:
- plus: 'if k_t > 1 else float(f"{k_t:.2g}")'
  why: the two roundings agree at k_t = 1 exactly (both show 1); they differ from there on, which
    the hand cases of tests/analysis/test_growth.py check (1.2349 shows 1.23, 0.0123 shows 0.012).
- plus: 'reason: str & None = None'
  why: an annotation; with `from __future__ import annotations` it is never evaluated.
- plus: np.dot(x, sl + sl.mean())
  why: x has zero mean, so adding instead of subtracting the mean of sl changes the dot product by mean
    · Σx = 0 (to rounding).
- plus: np.log(10001.0 / span)
  why: the top of the k_eff range moved by 0.01 %; the residual is flat there (e^(−k t) is below rounding
    for every frame but the first), so no optimum lies near it.
- plus: grid = np.linspace(lo, hi, 42)
  why: a finer grid; the bracket around the grid minimum still holds the one minimum of the residual.
- plus: grid[best - 2], grid[best + 1]
  why: a wider bracket for the bounded search around the same single minimum.
- plus: grid[best - 1], grid[best + 2]
  why: as above.
- plus: '"xatol": 2e-10'
  why: 2 × 10⁻¹⁰ in log k_eff is below every tolerance a result is compared to (10⁻⁸).
- plus: if best in (0, len(grid) + 1)
  why: the grid's top is never its minimum (the residual is flat long before it, and argmin takes the
    first of equal values), so only the lower-edge test ever fires.
- plus: if best in (0, len(grid) - 2)
  why: as above; index 39 is never the first minimum either (the flat region begins below it).
- plus: if not rise >= 0
  why: differs only when the fitted rise is exactly zero.
- plus: 1.0 + decay, rise * t * decay
  why: the columns (1, 1 + e^(−kt)) span the same space as (1, 1 − e^(−kt)); the asymptote s_0 + rise
    and k_eff, and so their covariances, are unchanged.
- plus: dof = max(len(t) - 3, 2)
  why: at least five points, so len(t) − 3 ≥ 2 already.
- plus: reshape(-2, 4)
  why: numpy reads any negative size as "infer".
- plus: '[0, 2e-12, 0]'
  why: a lower bound on τ_s that no fit comes near.
- plus: maxfev=20001
  why: one more evaluation allowed; no fit here needs that many.
conformation:
- plus: np.log(1001.0 * guess)
  why: the top of the ℓ_p search range moved by 0.1 %; a decay length that close to the edge is reported
    as None either way (the edge test).
- plus: '"xatol": 2e-10'
  why: 2 × 10⁻¹⁰ in log ℓ is below every tolerance a result is compared to (10⁻⁷).
- plus: found.x - lo <= 1e-6
  why: differs only when the optimum is exactly 10⁻⁶ from the edge.
- plus: hi - found.x <= 1e-6
  why: as above.
- plus: found.x - lo < 2e-06
  why: the edge margin doubled within the bounded search's own resolution; an optimum between 1 and 2
    ppm of the edge is an edge result either way.
- plus: hi - found.x < 2e-06
  why: as above.
- plus: lags = max(self.n_beads + 1, 1)
  why: two more lag slots that no frame fills (a chain of N beads has N − 1 bonds, lags 0…N − 2); lags
    without data are dropped.
- plus: lags = max(self.n_beads - 1, 2)
  why: one more slot only for N = 2, which no frame fills.
- plus: reshape(-2, beads.shape[-2], 2)
  why: numpy reads any negative size as "infer".
- plus: c[-1] > 1.0 - 1e-9
  why: differs only when c is exactly 1 − 10⁻⁹.
- plus: guess = -s[+1] / np.log(c[-1])
  why: the guess only centres the search range of 10⁻³…10³ × guess, and from the first lag it is N − 2
    times smaller, inside the range for every chain of fewer than 1000 beads.
- plus: guess = -s[-1] / np.log(c[+1])
  why: as above, from the first lag's correlation, which makes it about N − 2 times larger, inside the
    range.
engine_forces:
- plus: if r2 > cut * cut
  why: at r = 2^(1/6) σ the WCA force is 24 (2·½ − 1)·… = 0, so including that one radius adds nothing.
- plus: if r2 <= (WCA_CUT * s) ** 2
  why: at the cut the WCA energy is 4(¼ − ½) + 1 = 0, so including it adds nothing.
- plus: excluded = None
  why: None is falsy exactly where False was (with the JIT on, numba refuses to compile the mixed type,
    which fails every test).
sweeping:
- plus: size = grid.shape[1]
  why: the grid is always L × L.
- plus: j = grid[(px[i] - dx) % size, (py[i] + dy) % size]
  why: each tracer is joined to its left instead of its right neighbour; over all tracers every adjacent
    pair is still joined once from one side, so the clusters are the same.
- plus: j = grid[(px[i] + dx) % size, (py[i] - dy) % size]
  why: as above, below instead of above.
- plus: while offset <= span
  why: one more look, at offset = span, which is the band's far edge cell; found free or not, the next
    line returns "no free site", as before.
- plus: '        offset = 1'
  why: after a tracer is placed, the next search starts at offset 1 instead of just past it; every site
    in between is occupied (skipped or just filled), so it stops at the same free site.
- plus: ' = -2'
  why: a lifted tracer's cell is marked −2 instead of −1; every test of a cell is "< 0" or ">= 0".
- plus: sites[i] / size, sites[i] % size
  why: 'px is an int64 array: the float quotient of two non-negative integers is truncated on assignment,
    which is the floor.'
- plus: n_rec = 1
  why: n_rec is set to 1 before it is read whenever records are kept, and never read otherwise.
- plus: n_rec = None
  why: as above.
- plus: 'if record_every >= 0:'
  why: with record_every = 0 the start is written into the one spare row of records, of which none is
    returned.
- plus: np.random.randint(0, 2) != 0
  why: 'relabels the two outcomes of a fair draw: the same process (bands uniform in orientation, tested),
    another trajectory per seed, and the recorded orientation matches the sweep applied.'
- plus: np.random.randint(0, 2) == 1
  why: as above.
- plus: return n_sweeps, +1
  why: the halting line of a run is not read (run_sweeping keeps only the sweeps done).
- plus: return n_sweeps, -2
  why: as above.
- plus: if L <= 3 or
  why: 'L = 3 is refused either way: no w ≥ 1 has 2w + 1 < 3.'
- plus: if L < 4 or
  why: as above.
- plus: n_sweeps // record_every + 2 if record_every else 0
  why: one more row of records, never returned (positions are cut to the states kept).
- plus: np.zeros((max(n_records, 2), n_tracers, 2)
  why: as above.
- plus: n_clusters = np.zeros(n_sweeps + 2
  why: one more entry, cut off (counts are the first done + 1).
- plus: reshape(-2, 2)
  why: numpy reads any negative size as "infer".
- plus: '    return -2'
  why: callers test the line for >= 0 only.
- plus: n_sweeps // record_every + 1 if record_every else 1
  why: with nothing recorded, records keeps one spare row either way (max(n_records, 1)) and none is returned.
footprint:
- plus: row_lo = (min(ay, by) - radius - y0) / pixel - 1.5
  why: the scan starts one row lower, on a row whose centre lies below the capsule (below min y − r);
    that row has no interval and nothing is set.
- plus: row_hi = (max(ay, by) + radius - y0) / pixel + 0.5
  why: as above, one row above the capsule.
- plus: if not (row_hi > 0.0 and
  why: differs only for a capsule whose top is exactly on the first row's centre (a tie).
- plus: row_lo < ny - 1.0)
  why: as above, for the last row.
- plus: if not (col_hi > 0.0 and
  why: as above, for the first column.
- plus: col_lo < nx - 1.0)
  why: as above, for the last column.
- plus: row_lo <= ny + 1.0)
  why: 'the skip is a shortcut: a capsule starting up to two rows above the grid gets j0 ≥ ny > j1 from
    the clamps, and its empty loop sets nothing.'
- plus: col_lo <= nx + 1.0)
  why: as above, for columns (i0 ≥ nx > i1).
- plus: if h2 > 0
  why: differs only for a pixel row exactly tangent to an end disc (a tie, a centre at distance r).
- plus: if abs(coef) <= 1e-15
  why: the degenerate branch is for axis-parallel segments, whose coefficient is exactly 0; no direction
    has a component of exactly 1e-15.
- plus: if abs(coef) < 2e-15
  why: as above, for components between 1e-15 and 2e-15.
- plus: if not low < const <= high
  why: differs only when a pixel row passes exactly through an end bead (a tie), which the end disc covers
    anyway.
- plus: if not low <= const < high
  why: as above, at the other end.
- plus: r_lo, r_hi = np.inf, +np.inf
  why: the empty interval of an excluding constraint; the scanned rows lie within r of the segment, so
    the across constraint (the second) never excludes, and after the first an infinite r_lo stays infinite
    and the interval stays empty.
- plus: if r_lo < r_hi
  why: differs only for an interval of one point (a tie).
- plus: if lo >= hi
  why: as above.
- plus: '                break'
  why: 'the row without an interval never occurs: the scan is clipped to the capsule''s y extent, and
    a convex capsule meets every row inside it.'
- plus: 'grid[j, i0 : i1 + 1] = 2'
  why: every reader of the raster takes it as zero or nonzero (the distance transform, the bounding box,
    the plots).
- plus: np.pad(mask.astype(np.uint8), 2)
  why: one more ring of zeros outside the one that bounds the mask; the distance to the nearest zero is
    the same.
- plus: span / self.pixel_m < MAX_PIXELS
  why: differs only for an extent of exactly 4096 pixels.
- plus: n = int(np.ceil(span / self.pixel_m)) - 2
  why: the raster ends 4 pixels sooner, still beyond extent + d/2, the farthest a bead within the extent
    reaches.
- plus: self._bbox = np.array([n, +1, n, -1]
  why: the running maximum starts at 1 instead of −1; every chain within the extent sets pixels beyond
    column 1 (the margin is d + a pixel).
- plus: self._bbox = np.array([n, -2, n, -1]
  why: as above, from −2.
- plus: self._bbox = np.array([n, -1, n, +1]
  why: as above, for rows.
- plus: self._bbox = np.array([n, -1, n, -2]
  why: as above, for rows.
- plus: (self._grid.shape[1], +1, self._grid.shape[0], -1)
  why: as above, after a window closes.
- plus: (self._grid.shape[1], -2, self._grid.shape[0], -1)
  why: as above.
- plus: (self._grid.shape[1], -1, self._grid.shape[1], -1)
  why: the grid is square.
- plus: (self._grid.shape[1], -1, self._grid.shape[0], +1)
  why: as above, for rows.
- plus: (self._grid.shape[1], -1, self._grid.shape[0], -2)
  why: as above, for rows.
- plus: np.ndarray & None = None
  why: an annotation; with `from __future__ import annotations` it is never evaluated.
- plus: 'self._grid[j0 : j1 + 2, i0 : i1 + 1]'
  why: one more row beyond the window's box, all zeros, like the padding the distance transform adds.
- plus: 'self._grid[j0 : j1 + 1, i0 : i1 + 2]'
  why: as above, one more column.
reader:
- plus: 'Arena & None = None'
  why: an annotation; with `from __future__ import annotations` it is never evaluated.
- plus: 'str & None = None'
  why: as above.
- plus: 'FrameAssembler & None = None'
  why: as above.
- plus: 'BaseException] & None = None'
  why: as above.
- plus: 'def read(self, size: int = +1)'
  why: the default is never used; mcap's readers always pass a size to read().
- plus: 'def read(self, size: int = -2)'
  why: as above.
- plus: '        return False'
  why: readable() and seekable() of the counting wrapper; mcap never asks, it reads and seeks.
- plus: 'footer[25:30]'
  why: the footer read is 29 bytes long, so the slice ends at its end either way.
- plus: '    end = 1'
  why: the first chunk starts after the 8-byte magic and the header, never at offset 0 or 1.
- plus: 'index.chunk_start_offset <= end'
  why: a chunk is followed by its message index records, so the next chunk never starts where the last ended; a file without them falls back to file order, which reads the same frames.
- plus: 'stream.read(26)'
  why: one byte more than the fields read from it; the slices that follow take the same bytes.
- plus: 'if len(head) < 25 and head[0]'
  why: a short read is either empty (head[0] raises, and the file is read in file order, as the original does) or has its opcode checked next.
- plus: 'self.total_bytes + self.bytes_read'
  why: only bounds the progress count at the file's size; a file is never read past its size.
segment:
- plus: 'near = None'
  why: 'None is falsy as False is; `near` is only set True or read in `near and not other`.'
- plus: 'other = None'
  why: 'as above, `not None` is `not False`.'
- plus: 'yy, xx = y - dy, x + dx'
  why: 'dy runs over −2 … 2, symmetric, and is only used again as abs(dy); y − dy visits the same pixels.'
- plus: 'yy, xx = y + dy, x - dx'
  why: 'as above for dx.'
- plus: 'stats[ks, :5]'
  why: 'the kernel reads the box''s first four columns only; a fifth (the area) is carried along unread.'
- plus: 'np.float64), 2e-09)'
  why: 'the floor of an estimate of 0; such a blob''s count is 1 and no step is allowed on it (to 0 or to 2, beyond the slack), whatever the floor''s size.'
- plus: 'range(len(x) * 3 + 1)'
  why: 'with slack < 1 (the callers'' 0.9) each count moves at most once, always in the direction of the total; more rounds find diff = 0 or nothing allowed, and stop.'
- plus: 'range(len(x) * 2 - 1)'
  why: 'as above, at most len(x) steps are taken, and 2 len(x) − 1 ≥ len(x) rounds take them all.'
- plus: 'range(len(x) * 2 + 2)'
  why: 'as the first.'
- plus: '            continue'
  why: 'constrained_counts'' two breaks (diff = 0; no step allowed): the rounds that follow recompute the same and change nothing.'
- plus: 'step = 1.0 if diff >= 0 else -1.0'
  why: 'diff = 0 has already left the loop.'
- plus: 'cost = (2 / step * (n - x) + 1) / x'
  why: 'step is ±1, so 2/step = 2·step.'
- plus: 'cost = (2 * step * (n + x) + 1) / x'
  why: 'differs from the original by 4·step, the same for every blob in one round: the same argmin.'
