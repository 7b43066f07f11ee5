/* The raster core: a layer's strokes drawn antialiased onto RGB rows in one call.
 *
 * A stroke is its chain of cubic Beziers (a disc: one point, drawn as the SVG's line 0.01
 * long) stroked at radius r with round caps and joins, as cairo strokes it. Each Bezier is
 * flattened into as few straight pieces as the tolerance allows, and the stroke's outline is
 * walked once: the side at +r along the pieces, the round cap at the end, the side at -r
 * back, the cap at the start. Caps and the outsides of joins are cairo's pen (its polygon,
 * its count of vertices at its angles); where a join's two sides cross within both pieces,
 * they meet at that corner inside the turn (exact) and outside it while the corner keeps
 * within MITER_TOLERANCE of the arc; round a tight curl the inside goes through the join's
 * point, so that it keeps its winding. The outline is scan-converted by the signed area of
 * each of its edges in each pixel, accumulated in integer cells and summed along the row: a
 * pixel's coverage is the exact area of it inside the outline, its winding clamped to 1, so
 * the overlaps of a stroke with itself count once, and the inside of a run costs an addition
 * a pixel (a wide opaque stroke's run covered wholly is copied). The stroke is blended over
 * the image once, in integers as cairo blends, a row's bytes in a loop without branches.
 *
 * The same bytes on every platform and compiler: the geometry is IEEE double arithmetic in a
 * fixed order, built without -ffast-math and with -ffp-contract=off (no fused multiply-adds),
 * sqrt is correctly rounded, the pen's cos and sin are series of IEEE operations (not libm),
 * and everything after the coverage is integer. The geometry is worked out at the scale
 * alone; the outline's points are snapped to 1/256 of a pixel (as cairo's fixed point) and
 * only then moved by the image's offset, exactly for a band's whole rows, so a band
 * scan-converts the very numbers of the whole image; a pixel's coverage sums only its own
 * row's cells, so rows drawn in bands give the bytes of rows drawn whole. The caller
 * (painterly_vec/strokes/core.py) checks every shape and size first.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(_MSC_VER) && !defined(__STDC_VERSION__)
#define restrict __restrict  /* MSVC's C before /std:c11 spells C99's restrict so */
#endif

#define CHUNK_ROWS 32         /* rows of the image's width of cells held at once */
#define MAX_PIECES 1024       /* straight pieces a Bezier is flattened into, at most */
#define PEN_TOLERANCE 0.1     /* cairo's (the cairo canvas's), by which its pen is made */
#define MITER_TOLERANCE 0.05  /* pixels a join's outer corner may stand outside its arc */
#define MAX_PEN 16384         /* vertices of a pen, at most (huge brushes) */
#define SNAP 256.0            /* the outline's points are kept at 1/SNAP pixel */

typedef struct {
    double *xy;
    int64_t count, capacity;
} Polyline;

static int push(Polyline *line, double x, double y)
{
    if (line->count == line->capacity) {
        int64_t capacity = line->capacity ? 2 * line->capacity : 256;
        double *grown = realloc(line->xy, (size_t)capacity * 2 * sizeof(double));
        if (!grown)
            return -1;
        line->xy = grown;
        line->capacity = capacity;
    }
    line->xy[2 * line->count] = x;
    line->xy[2 * line->count + 1] = y;
    line->count++;
    return 0;
}

/* Smaller and larger of two numbers that are never NaN (libm's fmin and fmax are calls). */
static double lesser(double a, double b) { return a < b ? a : b; }
static double greater(double a, double b) { return a > b ? a : b; }

/* How many straight pieces keep within `tolerance` of a cubic: a uniform split into n keeps
 * within |P''|max / (8 n^2), and |P''| <= 6 max(|p0 - 2 p1 + p2|, |p1 - 2 p2 + p3|). */
static int pieces(const double *p, double tolerance)
{
    double ax = p[0] - 2 * p[2] + p[4], ay = p[1] - 2 * p[3] + p[5];
    double bx = p[2] - 2 * p[4] + p[6], by = p[3] - 2 * p[5] + p[7];
    double bend = greater(sqrt(ax * ax + ay * ay), sqrt(bx * bx + by * by));
    double n = ceil(sqrt(0.75 * bend / tolerance));
    return n < 1 ? 1 : n > MAX_PIECES ? MAX_PIECES : (int)n;
}

/* The handles and end (p[2..7]) of segment s of the clamped uniform B-spline over a
 * stroke's `n` control points: `blocks`' weights of four control points (spline.py's, in
 * the same sums and order as its packed_beziers, so the same bits). */
static void bezier(double *p, const double *control, int64_t n, int64_t s, const double *blocks)
{
    int64_t k = n > 3 ? n - 3 : 1, last = n - 1;
    int64_t block = n == 2 ? 9 : n == 3 ? 10
                    : 3 * (s < 2 ? s : 2) + (k - s < 3 ? k - s : 3) - 1;
    const double *w = blocks + 12 * block;
    for (int axis = 0; axis < 2; axis++) {
        for (int r = 0; r < 3; r++) {
            double v = w[4 * r] * control[2 * s + axis];
            for (int q = 1; q < 4; q++)  /* short strokes weigh the points past their end 0 */
                v = v + w[4 * r + q] * control[2 * (s + q < last ? s + q : last) + axis];
            p[2 * (r + 1) + axis] = v;
        }
    }
}

/* A stroke's `n` control points as a polyline in device pixels. */
static int flatten(Polyline *line, const double *control, int64_t n, const double *blocks,
                   const double *transform, double dot, double tolerance)
{
    double sx = transform[0], sy = transform[1], dx = transform[2], dy = transform[3];
    double p[8], start[2] = {control[0], control[1]};  /* each segment's start */
    line->count = 0;
    if (n == 1)  /* a disc: the SVG's line `dot` long, whose round caps make the disc */
        return push(line, sx * control[0] + dx, sy * control[1] + dy)
               || push(line, sx * (control[0] + dot) + dx, sy * control[1] + dy);
    if (push(line, sx * control[0] + dx, sy * control[1] + dy))
        return -1;
    int64_t k = n > 3 ? n - 3 : 1;
    for (int64_t s = 0; s < k; s++) {
        bezier(p, control, n, s, blocks);
        p[0] = start[0], p[1] = start[1];
        start[0] = p[6], start[1] = p[7];
        for (int q = 0; q < 4; q++)
            p[2 * q] = sx * p[2 * q] + dx, p[2 * q + 1] = sy * p[2 * q + 1] + dy;
        int count = pieces(p, tolerance);
        for (int i = 1; i <= count; i++) {
            double t = (double)i / count, u = 1 - t;
            double w0 = u * u * u, w1 = 3 * t * u * u, w2 = 3 * t * t * u, w3 = t * t * t;
            if (push(line, w0 * p[0] + w1 * p[2] + w2 * p[4] + w3 * p[6],
                     w0 * p[1] + w1 * p[3] + w2 * p[5] + w3 * p[7]))
                return -1;
        }
    }
    return 0;
}

/* floor(v) and ceil(v) kept within low..high, without libm's calls (x86-64's baseline has
 * no rounding instruction) and without branches: exact for every double, NaN excepted
 * (never given). */
static int floor_within(double v, int low, int high)
{
    v = greater(lesser(v, high), low);
    int i = (int)v;
    return i - (v < i);
}

static int ceil_within(double v, int low, int high)
{
    v = greater(lesser(v, high), low);
    int i = (int)v;
    return i + (v > i);
}

/* v to the nearest 1/SNAP pixel: the caller's bounds keep |v| SNAP within 2^55. */
static double snap(double v)
{
    double w = v * SNAP + 0.5;
    int64_t i = (int64_t)w;
    return (double)(i - (w < (double)i)) / SNAP;
}

/* A point of a stroke's polyline and the piece from it to the next point: its direction
 * and length (the last point's are 0). */
typedef struct {
    double x, y, ux, uy, length;
} Joint;

typedef struct {
    Joint *joints;
    int64_t pieces, capacity;  /* joints[0..pieces] are the stroke's */
} Spine;

/* The polyline's points without its pieces shorter than 1e-9 pixels (their direction is
 * noise). */
static int make_spine(Spine *spine, const Polyline *line)
{
    if (spine->capacity < line->count) {
        Joint *grown = realloc(spine->joints, (size_t)line->count * sizeof(Joint));
        if (!grown)
            return -1;
        spine->joints = grown;
        spine->capacity = line->count;
    }
    Joint *j = spine->joints;
    int64_t n = 0;
    j[0] = (Joint){line->xy[0], line->xy[1], 0, 0, 0};
    for (int64_t i = 1; i < line->count; i++) {
        double dx = line->xy[2 * i] - j[n].x, dy = line->xy[2 * i + 1] - j[n].y;
        double length = sqrt(dx * dx + dy * dy);
        if (!(length > 1e-9))
            continue;
        j[n].ux = dx / length, j[n].uy = dy / length, j[n].length = length;
        n++;
        j[n] = (Joint){line->xy[2 * i], line->xy[2 * i + 1], 0, 0, 0};
    }
    spine->pieces = n;
    return 0;
}

/* The cells an outline is scan-converted into, for a box of the image's rows and columns:
 * a cell holds the change of coverage from the pixel before it in its row (the signed area
 * its edges leave to their right, in ONE a pixel), so the sum along a row from its first
 * written cell is each pixel's area times its winding. In integers: an edge's part in a row
 * adds its height exactly (whole 1/SNAP of ONE), shared out so that its shares sum to it, so
 * a row's sum comes back to 0 exactly past the outline. */
typedef int64_t Cell;
#define ONE 65280  /* a pixel's whole coverage: 255 x 256, so a coverage of 255 is a shift */

typedef struct {
    Cell *cells;     /* rows x stride */
    int stride;      /* cells a row, x1 - x0 + 2: the last two take what passes column x1 - 1 */
    int x0, x1;      /* the image's columns held, [x0, x1): cell 0 is column x0 */
    int y0, rows;    /* the image's rows held */
    int *lo, *hi;    /* each row's cells written, [lo, hi) (empty: lo >= hi) */
    uint8_t *cover;  /* a row's coverage, 0..255, three times a pixel, as it is blended */
    double x, y;     /* where the outline is */
    double start_x, start_y;  /* where it began */
    double dx, dy;   /* the image's offset, added to the outline's points once snapped */
} Raster;

/* Add the part of an edge within one row (its cells `cell`, indexed by column, and its
 * written span *lo..*hi), from x `from` to `to` over `height` of the row (signed by the edge's
 * way up or down): each pixel's area right of it, as changes along the row. Outside the
 * columns x0..x1 held, what lies left of them covers them all and what lies right of them
 * none. */
static inline void span(Cell *cell, int *lo, int *hi, int x0, int x1, double from, double to,
                        double height)
{
    double left = lesser(from, to), right = greater(from, to);
    Cell total = (Cell)(height * ONE);
    if (left < x0 || right > x1) {
        int meets = right > x0 && left < x1, first_written = x1, end_written = x0;
        if (right > x1)  /* the row's sum runs on to the last column held */
            first_written = end_written = x1;
        if (right <= x0) {  /* wholly left of the columns: it covers them all */
            cell[x0] += total;
            first_written = x0, end_written = x0 + 1;
        } else if (meets) {
            double per_column = height * ONE / (right - left);  /* right > left here */
            if (left < x0) {
                Cell before = (Cell)(per_column * (x0 - left));
                cell[x0] += before, total -= before;
                first_written = x0, end_written = end_written > x0 + 1 ? end_written : x0 + 1;
                left = x0;
            }
            if (right > x1)
                total = (Cell)(per_column * (x1 - left)), right = x1;
        }
        *lo = first_written < *lo ? first_written : *lo;
        *hi = end_written > *hi ? end_written : *hi;
        if (!meets)
            return;
    }
    double units = (double)total;
    int i = (int)left, end;  /* left >= x0 >= 0 */
    if (right <= i + 2) {  /* within pixels i and i + 1, the most: without branches */
        double split = lesser(right, i + 1);
        double share = 1 - (right - split) / greater(right - left, 1e-300);  /* in pixel i */
        double area = share * (i + 1 - 0.5 * (left + split));  /* right of it in pixel i */
        double next = share + (1 - share) * (i + 2 - 0.5 * (split + right));  /* in i + 1 */
        Cell in_first = (Cell)(units * area), in_second = (Cell)(units * next);
        cell[i] += in_first;
        cell[i + 1] += in_second - in_first;
        cell[i + 2] += total - in_second;
        end = i + 3;
    } else {
        /* Across pixels i..end - 1 (three or more): the triangles in the first and the
         * last, slices between, each pixel's coverage after it cumulated so that the shares
         * sum to the total. */
        int last = ceil_within(right, x0, x1);
        double slope = 1 / (right - left), head = left - i, tail = right - (last - 1);
        Cell before = (Cell)(units * (0.5 * slope * (1 - head) * (1 - head)));
        cell[i] += before;
        for (int x = i + 1; x < last - 1; x++) {
            Cell after = (Cell)(units * (slope * (x - i + 0.5 - head)));
            cell[x] += after - before;
            before = after;
        }
        Cell after = (Cell)(units * (1 - 0.5 * slope * tail * tail));
        cell[last - 1] += after - before;
        cell[last] += total - after;
        end = last + 1;
    }
    *lo = i < *lo ? i : *lo;
    *hi = end > *hi ? end : *hi;
}

/* Scan-convert the edge from (xa, ya) to (xb, yb) in the rows held. */
static void edge(Raster *r, double xa, double ya, double xb, double yb)
{
    if (ya == yb)
        return;
    int up = ya > yb;  /* taken from its top down, without a branch */
    double xs[2] = {xa, xb}, ys[2] = {ya, yb};
    double x_top = xs[up], y_top = ys[up], x_bottom = xs[!up], y_bottom = ys[!up];
    double sign = 1 - 2 * up;
    int top = floor_within(y_top, r->y0, r->y0 + r->rows);
    int bottom = ceil_within(y_bottom, r->y0, r->y0 + r->rows);
    if (top >= bottom)
        return;
    size_t first = (size_t)(top - r->y0);
    Cell *cell = r->cells + first * (size_t)r->stride - r->x0;
    int *lo = r->lo + first, *hi = r->hi + first;
    /* Where it crosses each row's top, worked out from its ends (not stepped from the row
     * before), so that a band's rows get the same numbers. */
    double slope = (x_bottom - x_top) / (y_bottom - y_top), y = greater(y_top, top);
    double x = y_top < top ? x_top + (top - y_top) * slope : x_top;
    for (int row = top; row < bottom - 1; row++) {  /* the rows it crosses whole */
        double x_next = x_top + (row + 1 - y_top) * slope;
        span(cell, lo++, hi++, r->x0, r->x1, x, x_next, sign * (row + 1 - y));
        cell += r->stride;
        x = x_next, y = row + 1;
    }
    double y_end = lesser(y_bottom, bottom);  /* its last row, where it ends or is cut */
    double x_end = y_bottom <= bottom ? x_bottom : x_top + (bottom - y_top) * slope;
    span(cell, lo, hi, r->x0, r->x1, x, x_end, sign * (y_end - y));
}

static void move_to(Raster *r, double x, double y)
{
    r->x = r->start_x = snap(x) + r->dx;
    r->y = r->start_y = snap(y) + r->dy;
}

static void line_to(Raster *r, double x, double y)
{
    x = snap(x) + r->dx, y = snap(y) + r->dy;
    edge(r, r->x, r->y, x, y);
    r->x = x, r->y = y;
}

/* cairo's round pen for a radius: its polygon of n vertices on the circle at angles
 * 2 pi k / n, by which cairo draws round caps and joins (and so discs). */
typedef struct {
    double radius;
    int n;
    const double *cos, *sin;  /* vertex k's direction */
    const double *order;      /* its diamond angle (see diamond), rising with k */
    int top;                  /* the largest power of 2 below n */
    double miter;             /* the least 1 + cos(turn) of a join whose outside is a corner */
} Pen;

/* cos and sin of x in [0, pi / 2] by their series, the same bits everywhere (libm's are
 * not). */
static void cos_sin(double x, double *c, double *s)
{
    double x2 = x * x, term_c = 1, term_s = x, sum_c = 1, sum_s = x;
    for (int n = 1; n <= 12; n++) {
        term_c = -term_c * x2 / ((2 * n - 1) * (2 * n));
        term_s = -term_s * x2 / ((2 * n) * (2 * n + 1));
        sum_c += term_c, sum_s += term_s;
    }
    *c = sum_c, *s = sum_s;
}

/* A direction's angle as a number that rises with it, 0..4 round the turn from (1, 0)
 * (no atan2: libm's is not the same everywhere). */
static double diamond(double x, double y)
{
    if (y >= 0)
        return x >= 0 ? y / (x + y) : 1 - x / (y - x);
    return x < 0 ? 2 - y / (-x - y) : 3 + x / (x - y);
}

#define QUARTER_TURN 1.5707963267948966

/* The pen of `radius`, its directions in `table` (3 x MAX_PEN doubles): cairo's count of
 * vertices (_cairo_pen_vertices_needed), the fewest, even and at least 4, whose sides turn
 * by at most acos(1 - PEN_TOLERANCE / radius), at most MAX_PEN. */
static Pen make_pen(double radius, double *table)
{
    int low = 2, high = MAX_PEN / 2;  /* n / 2 */
    if (radius > PEN_TOLERANCE) {
        while (low < high) {
            int half = (low + high) / 2;
            double c, s;
            cos_sin(QUARTER_TURN * 2 / half, &c, &s);  /* n = 2 half >= 4: at most a quarter */
            if (c >= 1 - PEN_TOLERANCE / radius)
                high = half;
            else
                low = half + 1;
        }
    }
    Pen pen = {radius, 2 * low, table, table + MAX_PEN, table + 2 * MAX_PEN, 0, 0};
    double *cos = table, *sin = table + MAX_PEN, *order = table + 2 * MAX_PEN;
    for (int k = 0; k <= low; k++) {  /* half a turn, each from its nearer axis, then mirrored */
        double c, s;
        if (4 * k <= pen.n)
            cos_sin(QUARTER_TURN * 4 * k / pen.n, &c, &s);
        else
            cos_sin(QUARTER_TURN * 4 * (low - k) / pen.n, &c, &s), c = -c;
        cos[k] = c, sin[k] = s;
        if (k > 0 && k < low)
            cos[pen.n - k] = c, sin[pen.n - k] = -s;
    }
    for (int k = 0; k < pen.n; k++)
        order[k] = diamond(cos[k], sin[k]);
    for (pen.top = 1; 2 * pen.top < pen.n; pen.top *= 2)
        continue;
    double reach = 1 + MITER_TOLERANCE / radius;
    pen.miter = 2 / (reach * reach);
    return pen;
}

/* The pen's vertices strictly between directions a and b, going from a the way of falling
 * angle (as the outline's outsides turn), drawn to about (x, y). */
static void pen_arc(Raster *r, const Pen *pen, double x, double y, double ax, double ay,
                    double bx, double by)
{
    double at = diamond(ax, ay);
    int k = 0;  /* the last vertex at or before a: halving steps, without branches */
    for (int step = pen->top; step > 0; step /= 2)
        k = k + step < pen->n && pen->order[k + step] <= at ? k + step : k;
    if (!(pen->cos[k] * ay - pen->sin[k] * ax > 0))  /* not strictly past a */
        k = k ? k - 1 : pen->n - 1;
    for (int i = 0; i < pen->n; i++) {
        double vx = pen->cos[k], vy = pen->sin[k];
        if (!(vx * by - vy * bx < 0))  /* b is not yet past it */
            return;
        line_to(r, x + pen->radius * vx, y + pen->radius * vy);
        k = k ? k - 1 : pen->n - 1;
    }
}

/* The round cap about (x, y) from side a (where the outline is) round to side -a. */
static void cap(Raster *r, const Pen *pen, double x, double y, double ax, double ay)
{
    pen_arc(r, pen, x, y, ax, ay, -ax, -ay);
    line_to(r, x - pen->radius * ax, y - pen->radius * ay);
}

/* The join about (x, y) on the outline's side to the left of its way (u turned a quarter
 * toward y), coming in along unit u and going out along v, the pieces `in` and `out` long.
 * Where the two sides cross within both pieces' halves (radius tan(turn / 2) <= half of
 * each), the corner where they cross: exact inside the turn, and outside it while that is
 * within MITER_TOLERANCE of the arc. Else outside the turn the pen's arc, and inside it
 * through (x, y): a corner across a tight curl would wind the wrong way round its fold. A
 * reversal is an outside on one side only (`reversal_outside`), so that its tip is drawn
 * once. */
static void join(Raster *r, const Pen *pen, double x, double y, double ux, double uy,
                 double vx, double vy, double in, double out, int reversal_outside)
{
    double radius = pen->radius, cross = ux * vy - uy * vx, bend = 1 + ux * vx + uy * vy;
    double ax = -uy, ay = ux, bx = -vy, by = vx;
    int outside = (cross < 0) | ((cross == 0) & ((bend > 1) | reversal_outside));
    if (bend > 0 && radius * fabs(cross) < bend * 0.5 * lesser(in, out)
        && (bend >= pen->miter || !outside)) {
        double reach = radius / bend;
        line_to(r, x + reach * (ax + bx), y + reach * (ay + by));
        return;
    }
    line_to(r, x + radius * ax, y + radius * ay);
    if (outside)
        pen_arc(r, pen, x, y, ax, ay, bx, by);
    else
        line_to(r, x, y);
    line_to(r, x + radius * bx, y + radius * by);
}

/* The outline of the stroke along joints[0..pieces] at the pen's radius, scan-converted. */
static void outline(Raster *r, const Joint *j, int64_t pieces, const Pen *pen)
{
    double radius = pen->radius;
    if (!pieces) {  /* a single point: the disc, two caps */
        move_to(r, j->x + radius, j->y);
        cap(r, pen, j->x, j->y, 1, 0);
        cap(r, pen, j->x, j->y, -1, 0);
        return;
    }
    move_to(r, j->x - radius * j->uy, j->y + radius * j->ux);
    for (int64_t i = 0; i + 1 < pieces; i++) {  /* the left side, forth */
        const Joint *a = j + i, *b = a + 1;
        join(r, pen, b->x, b->y, a->ux, a->uy, b->ux, b->uy, a->length, b->length, 1);
    }
    const Joint *end = j + pieces, *last = end - 1;
    line_to(r, end->x - radius * last->uy, end->y + radius * last->ux);
    cap(r, pen, end->x, end->y, -last->uy, last->ux);
    for (int64_t i = pieces - 1; i > 0; i--) {  /* the right side, back */
        const Joint *a = j + i;
        join(r, pen, a->x, a->y, -a->ux, -a->uy, -a[-1].ux, -a[-1].uy, a->length,
             a[-1].length, 0);
    }
    line_to(r, j->x + radius * j->uy, j->y - radius * j->ux);
    cap(r, pen, j->x, j->y, j->uy, -j->ux);
    edge(r, r->x, r->y, r->start_x, r->start_y);
}

/* The pen of a disc with the area of the circle of `disc_radius`: the stroke's pen (cairo's
 * of `radius`), whose polygon's area is its circle's times sin(t) / t, t = 2 pi / n. */
static Pen disc_pen(Pen pen, double disc_radius)
{
    double angle = 4 * QUARTER_TURN / pen.n;
    pen.radius = disc_radius * sqrt(angle / pen.sin[1]);
    return pen;
}

/* a b / 255 rounded to the nearest, exactly, for a and b of 0..255 (pixman's way). */
static uint32_t times(uint32_t a, uint32_t b)
{
    uint32_t t = a * b + 128;
    return (t + (t >> 8)) >> 8;
}

/* A pixel's coverage of 255 from its cells' sum: its area times its winding, at most 1. */
static uint8_t coverage(Cell sum)
{
    Cell area = sum < 0 ? -sum : sum;
    area = area < ONE ? area : ONE;
    return (uint8_t)((area + 128) >> 8);
}

/* The pixels out[0..n) (bytes) blended with the colour's bytes `source` at coverage
 * `weight` (a byte a channel) as cairo's OVER blends 8-bit pixels: `source` is premultiplied
 * by `alpha`; at coverage m the source is source x m and alpha x m, and the pixel becomes
 * source + pixel x (1 - alpha x m), each product rounded. At coverage 0 a pixel keeps its
 * value and at 255 (opaque) takes the colour's: the loop needs no branch (and vectorizes). */
static void over(uint8_t *restrict out, const uint8_t *restrict source,
                 const uint8_t *restrict weight, int n, int alpha)
{
    if (alpha == 255) {  /* no clamp: times(s, w) <= times(255, w) = w, so the sum <= 255 */
        for (int k = 0; k < n; k++)
            out[k] = (uint8_t)(times(source[k], weight[k]) + times(out[k], 255 - weight[k]));
    } else {
        for (int k = 0; k < n; k++) {
            uint32_t v = times(source[k], weight[k])
                         + times(out[k], 255 - times(weight[k], (uint32_t)alpha));
            out[k] = (uint8_t)(v < 255 ? v : 255);
        }
    }
}

/* over() on a row's pixels first..last, in whole blocks of 16 bytes where the row has room
 * (so the loop runs vectorized to its end): the pixels past `last` must be at their values'
 * coverage or at 0 (kept as they are). */
static void over_pixels(uint8_t *row, const uint8_t *source, const uint8_t *weight, int first,
                        int last, int width, int alpha)
{
    int bytes = 3 * (last - first), room = 3 * (width - first), blocks = (bytes + 15) & ~15;
    over(row + 3 * (size_t)first, source + 3 * (size_t)first, weight + 3 * (size_t)first,
         blocks < room ? blocks : room, alpha);
}

/* The rows held summed into coverage and blended over the image; the cells read are
 * cleared (all 0 again for the next stroke). `source` is the colour over the columns held.
 * With `runs` (opaque strokes wide enough to have them), a row's first run covered wholly
 * takes the colour without a sum or a blend a pixel: from its first pixel, the cells with no
 * edge are skipped eight at a time. */
static void blend(uint8_t *rgb, int width, const Raster *r, const uint8_t *source, int alpha,
                  int runs)
{
    uint8_t *weight = r->cover - 3 * (size_t)r->x0;  /* a pixel's coverage, a byte a channel */
    source -= 3 * (size_t)r->x0;
    for (int j = 0; j < r->rows; j++) {
        int first = r->lo[j], end = r->hi[j], last = end < r->x1 ? end : r->x1;
        int x = first, run_first = last, run_end = last;  /* the run that takes the colour */
        Cell *cell = r->cells + (size_t)j * (size_t)r->stride - r->x0, sum = 0;
        for (int whole = 0; runs && x < last && !whole; x++) {  /* up to a whole pixel */
            sum += cell[x];
            cell[x] = 0;
            uint32_t m = coverage(sum), three = m * 0x010101u;
            memcpy(weight + 3 * (size_t)x, &three, 4);  /* its 4th byte is the next pixel's */
            whole = m == 255;
        }
        if (runs && x < last && x > first && weight[3 * (size_t)(x - 1)] == 255) {
            int after = x;  /* the whole pixel is x - 1; the run goes on while no edge */
            while (after + 8 <= last && !(cell[after] | cell[after + 1] | cell[after + 2]
                                          | cell[after + 3] | cell[after + 4] | cell[after + 5]
                                          | cell[after + 6] | cell[after + 7]))
                after += 8;
            while (after < last && !cell[after])
                after++;
            if (after - (x - 1) >= 8)  /* at least 8: the blocks blended before reach in 5 */
                run_first = x - 1, run_end = after;
            else
                memset(weight + 3 * (size_t)x, 255, 3 * (size_t)(after - x));
            x = after;
        }
        for (; x < last; x++) {
            sum += cell[x];
            cell[x] = 0;
            uint32_t three = coverage(sum) * 0x010101u;
            memcpy(weight + 3 * (size_t)x, &three, 4);
        }
        if (end > r->x1)  /* the two cells past the columns (hi is at most x1 + 2) */
            cell[r->x1] = cell[r->x1 + 1] = 0;
        if (first >= last)
            continue;
        memset(weight + 3 * (size_t)last, 0, 16);
        uint8_t *row = rgb + (size_t)(r->y0 + j) * (size_t)width * 3;
        over_pixels(row, source, weight, first, run_first, width, alpha);
        if (run_first < run_end) {
            memcpy(row + 3 * (size_t)run_first, source + 3 * (size_t)run_first,
                   3 * (size_t)(run_end - run_first));
            over_pixels(row, source, weight, run_end, last, width, alpha);
        }
    }
}

/* One stroke drawn onto rows 0..rows of the image, in chunks of rows whose cells fit
 * `cells` (CHUNK_ROWS x (width + 2)); lo and hi hold `rows` columns each. */
static void draw_stroke(uint8_t *rgb, int width, int rows, const Spine *spine, const Pen *pen,
                        const double *offset, const uint8_t *color, int alpha, Cell *cells,
                        uint8_t *cover, uint8_t *source, int *lo, int *hi)
{
    const Joint *j = spine->joints;
    double left = INFINITY, right = -INFINITY, top = INFINITY, bottom = -INFINITY;
    for (int64_t i = 0; i <= spine->pieces; i++) {
        left = lesser(left, j[i].x), right = greater(right, j[i].x);
        top = lesser(top, j[i].y), bottom = greater(bottom, j[i].y);
    }
    double reach = pen->radius + 1;
    left += offset[0], right += offset[0], top += offset[1], bottom += offset[1];
    Raster r = {cells, 0, floor_within(left - reach, 0, width),
                ceil_within(right + reach, 0, width), 0, 0, lo, hi, cover, 0, 0, 0, 0,
                offset[0], offset[1]};
    int y0 = floor_within(top - reach, 0, rows), y1 = ceil_within(bottom + reach, 0, rows);
    if (r.x0 >= r.x1)
        return;
    r.stride = r.x1 - r.x0 + 2;
    for (int x = 0; x < r.x1 - r.x0 + 5; x++)  /* the colour over the columns held, 15 bytes on */
        memcpy(source + 3 * (size_t)x, color, 3);
    /* A stroke narrower than the image takes more rows a chunk: most take one. */
    int most = (int)((int64_t)CHUNK_ROWS * (width + 2) / r.stride);
    for (int first = y0; first < y1; first += most) {
        r.y0 = first, r.rows = y1 - first < most ? y1 - first : most;
        for (int k = 0; k < r.rows; k++)
            lo[k] = r.x1 + 1, hi[k] = 0;
        outline(&r, j, spine->pieces, pen);
        blend(rgb, width, &r, source, alpha, alpha == 255 && pen->radius >= 6);
    }
}

/* Draw `count` strokes onto `rgb` (rows x width x 3), in their order. Stroke i's control
 * points are rows starts[i]..ends[i] of `points` (x, y pairs, source pixels), made
 * Beziers by `blocks` (11 x 3 x 4) and drawn at device x = transform[0] x + transform[2],
 * y = transform[1] y + transform[3], at `radius` device pixels (a disc with the area of the
 * circle of `disc_radius`), in colors[i] (RGB, premultiplied by alpha) at `alpha` of 255.
 * Returns 0, or -1 when memory ran out. */
int pv_draw_strokes(uint8_t *rgb, int width, int rows, const double *points,
                    const int64_t *starts, const int64_t *ends, int64_t count,
                    const uint8_t *colors,
                    const double *blocks, const double *transform, double radius,
                    double disc_radius, double dot, int alpha, double tolerance)
{
    Polyline line = {NULL, 0, 0};
    Spine spine = {NULL, 0, 0};
    Cell *cells = calloc((size_t)CHUNK_ROWS * ((size_t)width + 2), sizeof(Cell));
    uint8_t *cover = malloc(3 * (size_t)width + 16), *source = malloc(3 * (size_t)width + 16);
    int *lo = malloc(sizeof(int) * (size_t)rows), *hi = malloc(sizeof(int) * (size_t)rows);
    double *table = malloc(3 * MAX_PEN * sizeof(double));
    int status = cells && cover && source && lo && hi && table ? 0 : -1;
    Pen stroke_pen, dot_pen;
    /* The strokes are flattened and outlined at the scale alone, and the offset added to the
     * outline's snapped points: exactly, for a band's whole rows, so a band's geometry is
     * the whole image's to the bit. */
    const double scale[4] = {transform[0], transform[1], 0, 0}, *offset = transform + 2;
    if (!status) {
        stroke_pen = make_pen(radius, table);
        dot_pen = disc_pen(stroke_pen, disc_radius);
    }
    for (int64_t i = 0; i < count && !status; i++) {
        int64_t n = ends[i] - starts[i];
        if (n < 1)  /* a stroke of no points is nothing (the caller never gives one) */
            continue;
        status = flatten(&line, points + 2 * starts[i], n, blocks, scale, dot, tolerance)
                 || make_spine(&spine, &line);
        if (!status)
            draw_stroke(rgb, width, rows, &spine, n == 1 ? &dot_pen : &stroke_pen, offset,
                        colors + 3 * i, alpha, cells, cover, source, lo, hi);
    }
    free(line.xy);
    free(spine.joints);
    free(table);
    free(cells);
    free(cover);
    free(source);
    free(lo);
    free(hi);
    return status;
}
