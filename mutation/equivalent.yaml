# Survivors judged equivalent: the mutant cannot change any result (only speed, or nothing).
# `plus` is a substring of the mutant's "+" line; mutation/run.py --table counts them apart.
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
  why: 'a wrong extent only changes the grid: cell indices are clipped into the last cell and each
    cell stays at least one radius wide, so the 3 × 3 search still sees every pair (the offset strips
    of test_agrees_with_scipy exercise it).'
- plus: cx = min(int((xy[i, 0] - xmin) * cell_x), nx - 1)
  why: 'the same clipping: every point lands in a consistent cell, the last one holding the overflow,
    and neighbours of the same or adjacent cells are all compared.'
- plus: cy = min(int((xy[i, 1] - ymin) * cell_y), ny - 1)
  why: as above.
