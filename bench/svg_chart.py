"""Plain SVG charts for the benchmarks' plots (no plotting library on the machines): a line
chart of named series on linear or logarithmic axes and a grouped bar chart.

    line_chart(path, series, x_label, y_label, log_x=False, log_y=False)
        series: [(name, [(x, y), ...]), ...]; optional reference=(name, [(x, y), ...]) is
        drawn as a dashed black line.
    bar_chart(path, groups, series, values, y_label, log_y=False)
        groups: labels along x; series: names of the bars of each group; values[s][g].
"""

import math
import os

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
           "#17becf"]
WIDTH, HEIGHT, LEFT, RIGHT, TOP, BOTTOM = 780, 420, 80, 230, 20, 60


def _nice(value):
    return "%g" % float("%.3g" % value)


class _Axis:
    """A map of data values onto pixels, with ticks at decades (log) or at 1, 2, 5 x 10^k."""

    def __init__(self, values, log, low, high, include_zero=False):
        values = [v for v in values if not log or v > 0]
        lo, hi = min(values), max(values)
        if include_zero and not log:
            lo = min(lo, 0.0)
        self.log = log
        if log:
            self.lo, self.hi = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
            if self.hi == self.lo:
                self.hi += 1
            self.ticks = [10.0 ** d for d in range(self.lo, self.hi + 1)]
        else:
            span = (hi - lo) or abs(hi) or 1.0
            raw = span / 5
            step = min((m * 10 ** math.floor(math.log10(raw)) for m in (1, 2, 5, 10)
                        if m * 10 ** math.floor(math.log10(raw)) >= raw))
            self.lo, self.hi = step * math.floor(lo / step), step * math.ceil(hi / step)
            if self.hi == self.lo:
                self.hi = self.lo + step
            count = int(round((self.hi - self.lo) / step))
            self.ticks = [self.lo + k * step for k in range(count + 1)]
        self.low, self.high = low, high

    def __call__(self, v):
        if self.log:
            f = (math.log10(v) - self.lo) / (self.hi - self.lo)
        else:
            f = (v - self.lo) / (self.hi - self.lo)
        return self.low + f * (self.high - self.low)


def _frame(x_label, y_label):
    return ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
            'font-family="sans-serif" font-size="12">' % (WIDTH, HEIGHT),
            '<rect width="100%" height="100%" fill="white"/>',
            '<text x="%d" y="%d" text-anchor="middle">%s</text>' % (
                (LEFT + WIDTH - RIGHT) // 2, HEIGHT - 14, x_label),
            '<text transform="translate(18,%d) rotate(-90)" text-anchor="middle">%s</text>' % (
                (TOP + HEIGHT - BOTTOM) // 2, y_label)]


def _y_grid(out, y):
    for t in y.ticks:
        out.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (
            LEFT, y(t), WIDTH - RIGHT, y(t)))
        out.append('<text x="%d" y="%.1f" text-anchor="end">%s</text>' % (
            LEFT - 6, y(t) + 4, _nice(t)))


def _legend(out, names, dashed=None):
    for k, name in enumerate(names):
        ly = TOP + 16 + 20 * k
        out.append('<rect x="%d" y="%d" width="22" height="4" fill="%s"/>' % (
            WIDTH - RIGHT + 12, ly - 2, COLOURS[k % len(COLOURS)]))
        out.append('<text x="%d" y="%d">%s</text>' % (WIDTH - RIGHT + 40, ly + 4, name))
    if dashed:
        ly = TOP + 16 + 20 * len(names)
        out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black" stroke-dasharray="5,3"/>'
                   % (WIDTH - RIGHT + 12, ly, WIDTH - RIGHT + 34, ly))
        out.append('<text x="%d" y="%d">%s</text>' % (WIDTH - RIGHT + 40, ly + 4, dashed))


def _write(path, out):
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="black"/>' % (
        LEFT, TOP, WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM))
    out.append('</svg>')
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def line_chart(path, series, x_label, y_label, log_x=False, log_y=False, reference=None,
               markers=True):
    every = [p for _, points in series for p in points] + (reference[1] if reference else [])
    x = _Axis([p[0] for p in every], log_x, LEFT, WIDTH - RIGHT)
    y = _Axis([p[1] for p in every], log_y, HEIGHT - BOTTOM, TOP)
    out = _frame(x_label, y_label)
    for t in x.ticks:
        out.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#ddd"/>' % (
            x(t), TOP, x(t), HEIGHT - BOTTOM))
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' % (
            x(t), HEIGHT - BOTTOM + 16, _nice(t)))
    _y_grid(out, y)
    if reference:
        out.append('<polyline fill="none" stroke="black" stroke-dasharray="5,3" points="%s"/>' % (
            " ".join("%.1f,%.1f" % (x(a), y(b)) for a, b in reference[1])))
    for k, (_, points) in enumerate(series):
        colour = COLOURS[k % len(COLOURS)]
        kept = [(a, b) for a, b in points if (not log_x or a > 0) and (not log_y or b > 0)]
        out.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (
            colour, " ".join("%.1f,%.1f" % (x(a), y(b)) for a, b in kept)))
        if markers:
            for a, b in kept:
                out.append('<circle cx="%.1f" cy="%.1f" r="3.5" fill="%s"/>' % (
                    x(a), y(b), colour))
    _legend(out, [name for name, _ in series], reference[0] if reference else None)
    _write(path, out)


def bar_chart(path, groups, series, values, y_label, log_y=False):
    every = [v for row in values for v in row if v is not None]
    y = _Axis(every, log_y, HEIGHT - BOTTOM, TOP, include_zero=True)
    out = _frame("", y_label)
    _y_grid(out, y)
    slot = (WIDTH - LEFT - RIGHT) / len(groups)
    bar = 0.8 * slot / len(series)
    base = y(y.ticks[0]) if log_y else y(0.0)
    for g, group in enumerate(groups):
        x0 = LEFT + g * slot + 0.1 * slot
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%s</text>' % (
            LEFT + (g + 0.5) * slot, HEIGHT - BOTTOM + 16, group))
        for s in range(len(series)):
            v = values[s][g]
            if v is None or (log_y and v <= 0):
                continue
            top = y(v)
            out.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="%s"/>' % (
                x0 + s * bar, min(top, base), bar * 0.92, abs(base - top),
                COLOURS[s % len(COLOURS)]))
    _legend(out, series)
    _write(path, out)
