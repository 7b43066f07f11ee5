/* The raster core: a layer's strokes drawn antialiased onto RGB rows in one call.
 *
 * A stroke is its chain of cubic Beziers (a disc: one point, drawn as the SVG's line 0.01
 * long) stroked at radius r with round caps and joins. Each Bezier is flattened into as few
 * straight pieces as the tolerance allows; the stroke is then the union of the capsules
 * around its pieces (all points within r of a piece), which is exactly a round-joined,
 * round-capped stroke of the polyline. A pixel's coverage is the largest over the pieces of
 * the area of the pixel inside the edge nearest its centre (box_coverage); coverages are kept
 * as 0..255 in a buffer of the stroke's rows, and the stroke is blended over the image once,
 * in integers as cairo blends, so overlapping pieces never darken it twice.
 *
 * The same bytes on every platform and compiler: the geometry is IEEE double arithmetic in a
 * fixed order, built without -ffast-math and with -ffp-contract=off (no fused multiply-adds),
 * sqrt is correctly rounded, and everything after the coverage is integer. A pixel's value
 * depends on its own coordinates only, so rows drawn in bands give the bytes of rows drawn
 * whole. The caller (painterly_vec/strokes/core.py) checks every shape and size first.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define CHUNK_ROWS 64    /* rows of a stroke's coverage held at once: memory 64 x width */
#define MAX_PIECES 1024  /* straight pieces a Bezier is flattened into, at most */
#define EDGE_SHIFT (1.0 / 12)  /* see pv_draw_strokes */
#define HALF_DIAGONAL 0.70711  /* a pixel's corners from its centre, rounded up */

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

/* A straight piece of a stroke, from a to a + d, with what every row asks of it. */
typedef struct {
    double ax, ay, dx, dy;
    double ux, uy, length;  /* its direction and length */
    double over_ux, over_uy;  /* 1 / ux and 1 / uy (0 where those are 0) */
    double scale;  /* 1 / length^2 (0 for no length) */
    int with_end;  /* whether the disc at its end is its own (the stroke's last piece) */
    int with_start;  /* whether the disc at its start is (the stroke's first piece) */
    double before_ux, before_uy;  /* the piece before's direction (else unused) */
    double over_before_ux;  /* 1 / before_ux (0 where that is 0) */
} Piece;

static Piece piece(const double *a, const double *b, const Piece *before, int with_end)
{
    Piece p;
    p.with_start = before == NULL;
    p.before_ux = before ? before->ux : 0, p.before_uy = before ? before->uy : 0;
    p.over_before_ux = before ? before->over_ux : 0;
    p.ax = a[0], p.ay = a[1], p.dx = b[0] - a[0], p.dy = b[1] - a[1];
    p.length = sqrt(p.dx * p.dx + p.dy * p.dy);
    p.ux = p.length > 0 ? p.dx / p.length : 0, p.uy = p.length > 0 ? p.dy / p.length : 0;
    p.over_ux = p.ux != 0 ? 1 / p.ux : 0, p.over_uy = p.uy != 0 ? 1 / p.uy : 0;
    p.scale = p.length > 0 ? 1 / (p.length * p.length) : 0;
    p.with_end = with_end;
    return p;
}

/* Narrow [*low, *high) to the X where c X + k >= 0 (`over_c` is 1 / c, or 0). */
static void keep(double c, double over_c, double k, double *low, double *high, int *empty)
{
    if (c > 0)
        *low = greater(*low, -k * over_c);
    else if (c < 0)
        *high = lesser(*high, -k * over_c);
    else
        *empty |= k < 0;
}

/* Widen [*l, *h) by where a row `ry2` (squared) from a disc's centre x meets it at `reach2`. */
static inline void chord(double x, double ry2, double reach2, double *l, double *h)
{
    if (ry2 < reach2) {
        double w = sqrt(reach2 - ry2);
        *l = lesser(*l, x - w), *h = greater(*h, x + w);
    }
}

/* Narrow the band's along bounds [low, high) (empty: none) by its across bounds at `reach`,
 * and widen [*lo, *hi) by what is left. */
static inline void across_bounds(const Piece *p, double across, double reach, double low,
                                 double high, int empty, double *lo, double *hi)
{
    if (p->uy != 0) {
        double x1 = (across - reach) * p->over_uy, x2 = (across + reach) * p->over_uy;
        low = greater(low, lesser(x1, x2)), high = lesser(high, greater(x1, x2));
    } else
        empty |= fabs(across) >= reach;
    if (!empty && low < high)
        *lo = lesser(*lo, p->ax + low), *hi = greater(*hi, p->ax + high);
}

/* Where the row of centre height `cy` meets the points nearer than `outer` to the piece's
 * own part, [lo[0], hi[0]), and nearer than `inner` (<= outer), [lo[1], hi[1]); returns
 * whether the outer span is not empty. Its own part is the band along it and, at its start,
 * the wedge of the disc there between the piece before's end and its own start (the outside
 * of the join; the whole disc, the cap, for a stroke's first piece, and the cap at its end
 * for its last). Every pixel is so measured by a piece whose nearest point to it is nearest
 * on the whole stroke, with no other piece's sides measured again. A span is the hull of the
 * band's and the wedge's: it may take in a few pixels nearer another piece, measured here
 * too, never one farther than its reach from the stroke. The two reaches share the work of
 * the row's half-planes. */
static inline int span(const Piece *p, double cy, double outer, double inner, double *lo,
                       double *hi)
{
    double ry = cy - p->ay, ry2 = ry * ry, outer2 = outer * outer, inner2 = inner * inner;
    lo[0] = lo[1] = INFINITY, hi[0] = hi[1] = -INFINITY;
    if (p->with_start) {
        chord(p->ax, ry2, outer2, lo, hi);
        chord(p->ax, ry2, inner2, lo + 1, hi + 1);
    } else if (ry2 < outer2) {
        /* At X = x - a.x: within the disc, behind this piece's start (X ux + ry uy <= 0) and
         * past the piece before's end (X ux' + ry uy' >= 0). */
        double low = -INFINITY, high = INFINITY;
        int empty = 0;
        keep(-p->ux, -p->over_ux, -ry * p->uy, &low, &high, &empty);
        keep(p->before_ux, p->over_before_ux, ry * p->before_uy, &low, &high, &empty);
        for (int k = 0; k < 2 && !empty; k++) {
            double reach2 = k ? inner2 : outer2;
            if (ry2 >= reach2)
                break;
            double w = sqrt(reach2 - ry2), l = greater(-w, low), h = lesser(w, high);
            if (l < h)
                lo[k] = lesser(lo[k], p->ax + l), hi[k] = greater(hi[k], p->ax + h);
        }
    }
    if (p->with_end) {
        double ey = cy - (p->ay + p->dy), ey2 = ey * ey;
        chord(p->ax + p->dx, ey2, outer2, lo, hi);
        chord(p->ax + p->dx, ey2, inner2, lo + 1, hi + 1);
    }
    if (p->length > 0) {
        /* At X = x - a.x: along = X ux + ry uy in [0, length] and across = ry ux - X uy in
         * (-reach, reach). */
        double along = ry * p->uy, across = ry * p->ux;
        double low = -INFINITY, high = INFINITY;
        int empty = 0;
        if (p->ux != 0) {
            double x1 = -along * p->over_ux, x2 = (p->length - along) * p->over_ux;
            low = lesser(x1, x2), high = greater(x1, x2);
        } else
            empty = along < 0 || along > p->length;
        across_bounds(p, across, outer, low, high, empty, lo, hi);
        across_bounds(p, across, inner, low, high, empty, lo + 1, hi + 1);
    }
    return lo[0] < hi[0];
}

/* The pixels whose centres lie in [lo, hi), as columns [*first, *last) within left..right. */
static inline void columns(double lo, double hi, int left, int right, int *first, int *last)
{
    *first = ceil_within(lo - 0.5, left, right);
    *last = ceil_within(hi - 0.5, *first, right);
}

/* How much of a pixel (a unit square) the half-plane covers whose edge passes `inside`
 * from its centre (negative: outside) with normal (u, v), of 255: the area in closed form,
 * exact for a straight edge and very near it for one curved as a brush's (radius 1 or more).
 */
static inline int box_coverage(double inside, double u, double v)
{
    if (u < v) {
        double swap = u;
        u = v, v = swap;
    }
    double w = u + v, t = inside + w / 2;  /* t: how far the edge has come in, 0 .. w */
    if (t <= 0)
        return 0;
    if (t >= w)
        return 255;
    double area = t < v ? t * t / (2 * u * v)
                  : t < u ? (t - v / 2) / u
                  : 1 - (w - t) * (w - t) / (2 * u * v);
    return (int)(area * 255 + 0.5);
}

/* Raise row[x0..x1) to each pixel's coverage by the piece at `radius` (box_coverage of the
 * edge nearest its centre). Pixels that an earlier piece covered wholly are left as they
 * are. */
static inline void ramp(uint8_t *row, int x0, int x1, double cy, const Piece *p, double radius)
{
    double py = cy - p->ay;
    for (int x = x0; x < x1; x++) {
        if (row[x] == 255)
            continue;
        double px = x + 0.5 - p->ax;
        double t = (px * p->dx + py * p->dy) * p->scale;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        double ex = px - t * p->dx, ey = py - t * p->dy;
        double d = sqrt(ex * ex + ey * ey), over_d = d > 0 ? 1 / d : 0;
        int level = d > 0 ? box_coverage(radius - d, fabs(ex) * over_d, fabs(ey) * over_d)
                          : box_coverage(radius, 1, 0);
        if (level > row[x])
            row[x] = (uint8_t)level;
    }
}

/* Coverage of one piece at `radius` raised into rows y0..y0 + rows of `cover`, a buffer
 * `stride` wide whose column 0 is image column x0. The pixels whose corners are all within
 * the radius are set to 255 in a run; only those the edge crosses are measured. Columns
 * touched widen lo/hi. */
static void capsule(uint8_t *cover, int stride, int x0, int y0, int rows, int width,
                    const Piece *p, double radius, int *lo, int *hi)
{
    double outer = radius + HALF_DIAGONAL, inner = radius - HALF_DIAGONAL;
    /* The rows of its own part (with a margin for rounding): the band's (outer |ux| above and
     * below the piece), the wedge's at its start (the sector of the disc between the two
     * pieces' normals, reaching the disc's top or bottom only where it holds the upward or
     * downward direction), the disc's at its end only for the last piece. */
    double reach = outer + 1e-6, band = reach * fabs(p->ux), by = p->ay + p->dy;
    double up = reach, down = reach;  /* the wedge's rows above and below its centre */
    if (!p->with_start) {
        double across = reach * greater(fabs(p->ux), fabs(p->before_ux));
        up = p->uy >= 0 && p->before_uy <= 0 ? reach : across;
        down = p->uy <= 0 && p->before_uy >= 0 ? reach : across;
    }
    double y_low = lesser(lesser(p->ay, by) - band, p->ay - up);
    double y_high = greater(greater(p->ay, by) + band, p->ay + down);
    if (p->with_end)
        y_low = lesser(y_low, by - outer), y_high = greater(y_high, by + outer);
    int top = floor_within(y_low, y0, y0 + rows);
    int bottom = ceil_within(y_high, y0, y0 + rows);
    for (int y = top; y < bottom; y++) {
        double cy = y + 0.5, l[2], h[2];
        int first, last, inside, past;
        if (!span(p, cy, outer, inner, l, h))
            continue;
        columns(l[0], h[0], x0, x0 + width, &first, &last);
        if (first >= last)
            continue;
        if (inner > 0 && l[1] < h[1])
            columns(l[1], h[1], first, last, &inside, &past);
        else
            inside = past = last;
        uint8_t *row = cover + (size_t)(y - y0) * stride - x0;
        ramp(row, first, inside, cy, p, radius);
        if (past > inside)
            memset(row + inside, 255, (size_t)(past - inside));
        ramp(row, past, last, cy, p, radius);
        if (first < lo[y - y0])
            lo[y - y0] = first;
        if (last > hi[y - y0])
            hi[y - y0] = last;
    }
}

/* a b / 255 rounded to the nearest, exactly, for a and b of 0..255 (pixman's way). */
static uint32_t times(uint32_t a, uint32_t b)
{
    uint32_t t = a * b + 128;
    return (t + (t >> 8)) >> 8;
}

/* The covered pixels of rows y0.. blended over the image as cairo's OVER blends 8-bit
 * pixels: `color` is premultiplied by `alpha`; at coverage m the source is color x m and
 * alpha x m, and the pixel becomes source + pixel x (1 - alpha x m), each product rounded.
 * The coverage read is cleared: `cover` is all 0 again for the next stroke. */
static void blend(uint8_t *rgb, int width, uint8_t *cover, int stride, int x0, int y0,
                  int rows, const int *lo, const int *hi, const uint8_t *color, int alpha)
{
    uint8_t pattern[3 * 8];  /* eight pixels of the colour, for runs covered wholly */
    for (int i = 0; i < 8; i++)
        memcpy(pattern + 3 * i, color, 3);
    const uint64_t whole = ~(uint64_t)0;
    for (int j = 0; j < rows; j++) {
        uint8_t *row = cover + (size_t)j * stride - x0;
        uint8_t *out = rgb + ((size_t)(y0 + j) * width) * 3;
        for (int x = lo[j]; x < hi[j]; x++) {
            uint32_t m = row[x];
            uint8_t *px = out + 3 * (size_t)x;
            if (!m)
                continue;
            if (m == 255 && alpha == 255) {
                uint64_t eight;
                if (x + 8 <= hi[j] && (memcpy(&eight, row + x, 8), eight == whole)) {
                    memcpy(px, pattern, sizeof pattern);
                    memset(row + x, 0, 8);
                    x += 7;
                } else {
                    px[0] = color[0], px[1] = color[1], px[2] = color[2];
                    row[x] = 0;
                }
                continue;
            }
            uint32_t a = alpha == 255 ? m : times(m, (uint32_t)alpha);
            row[x] = 0;
            for (int c = 0; c < 3; c++) {
                uint32_t v = times(color[c], m) + times(px[c], 255 - a);
                px[c] = (uint8_t)(v < 255 ? v : 255);
            }
        }
    }
}

/* One stroke's polyline drawn onto rows 0..rows of the image, in chunks of rows whose
 * coverage fits `cover` (CHUNK_ROWS x width bytes; lo and hi hold `rows` columns each). */
static void draw_line(uint8_t *rgb, int width, int rows, const Polyline *line, double radius,
                      const uint8_t *color, int alpha, uint8_t *cover, int *lo, int *hi)
{
    double left = INFINITY, right = -INFINITY, top = INFINITY, bottom = -INFINITY;
    for (int64_t i = 0; i < line->count; i++) {
        left = lesser(left, line->xy[2 * i]), right = greater(right, line->xy[2 * i]);
        top = lesser(top, line->xy[2 * i + 1]), bottom = greater(bottom, line->xy[2 * i + 1]);
    }
    double reach = radius + 1;
    int x0 = floor_within(left - reach, 0, width);
    int x1 = ceil_within(right + reach, 0, width);
    int y0 = floor_within(top - reach, 0, rows);
    int y1 = ceil_within(bottom + reach, 0, rows);
    int stride = x1 - x0;
    /* A stroke narrower than the image takes more rows a chunk: most take one. */
    int most = stride > 0 ? (int)((int64_t)CHUNK_ROWS * width / stride) : 0;
    for (int first = y0; first < y1 && stride > 0; first += most) {
        int chunk = y1 - first < most ? y1 - first : most;
        for (int j = 0; j < chunk; j++)
            lo[j] = x1, hi[j] = x0;
        Piece p, before = {0};
        for (int64_t i = 0; i + 1 < line->count; i++) {
            p = piece(line->xy + 2 * i, line->xy + 2 * i + 2, i ? &before : NULL,
                      i + 2 == line->count);
            capsule(cover, stride, x0, first, chunk, stride, &p, radius, lo, hi);
            before = p;
        }
        blend(rgb, width, cover, stride, x0, first, chunk, lo, hi, color, alpha);
    }
}

/* Draw `count` strokes onto `rgb` (rows x width x 3), in their order. Stroke i's control
 * points are rows starts[i]..ends[i] of `points` (x, y pairs, source pixels), made
 * Beziers by `blocks` (11 x 3 x 4) and drawn at device x = transform[0] x + transform[2],
 * y = transform[1] y + transform[3], at `radius` device pixels (a disc at `disc_radius`),
 * in colors[i] (RGB, premultiplied by alpha) at `alpha` of 255. A ramp measured from the
 * true edge adds about pi / 12 to a disc's area (pi (r^2 + 1/12) for the linear ramp) and so
 * to every stroke's two caps: drawn at the edge sqrt(r^2 - 1/12), a stroke covers its true
 * area, and a straight side moves in by under 0.05 pixels for radii of 1 or more.
 * Returns 0, or -1 when memory ran out. */
int pv_draw_strokes(uint8_t *rgb, int width, int rows, const double *points,
                    const int64_t *starts, const int64_t *ends, int64_t count,
                    const uint8_t *colors,
                    const double *blocks, const double *transform, double radius,
                    double disc_radius, double dot, int alpha, double tolerance)
{
    Polyline line = {NULL, 0, 0};
    uint8_t *cover = calloc((size_t)CHUNK_ROWS, (size_t)width);  /* kept 0 by blend */
    int *lo = malloc(sizeof(int) * (size_t)rows), *hi = malloc(sizeof(int) * (size_t)rows);
    int status = cover && lo && hi ? 0 : -1;
    double edge = sqrt(greater(radius * radius - EDGE_SHIFT, radius * radius / 2));
    double disc_edge = sqrt(greater(disc_radius * disc_radius - EDGE_SHIFT,
                                    disc_radius * disc_radius / 2));
    for (int64_t i = 0; i < count && !status; i++) {
        int64_t n = ends[i] - starts[i];
        status = flatten(&line, points + 2 * starts[i], n, blocks, transform, dot, tolerance);
        if (!status)
            draw_line(rgb, width, rows, &line, n == 1 ? disc_edge : edge, colors + 3 * i,
                      alpha, cover, lo, hi);
    }
    free(line.xy);
    free(cover);
    free(lo);
    free(hi);
    return status;
}
