/*
 * A plain C yardstick of the javelin's flight: the model of docs/flight-model.md written once more, without
 * the program's lanes, table kernel or threads, to time the program against (docs/performance.md, "Against a
 * plain C RK4"). C99, libm only, one thread, no SIMD intrinsics: what a careful engineer would write in an
 * afternoon, compiled with `cc -O2 -march=native`.
 *
 *   javelin-yard map MODEL.flat [--x VAR:FROM:TO:N] [--y VAR:FROM:TO:N] [release flags] [--precise]
 *   javelin-yard flights MODEL.flat N [release flags] [--sd VAR=SD]... [--seed S] [--draws]
 *
 * `map` flies the grid `javelin map` flies (by default --x angle:20:50:101 --y attack:-10:20:101) and prints
 * the same CSV (`angle_deg,attack_deg,range_m,first_contact`, the range to 0.1 mm, or to 17 digits with
 * --precise). `flights` flies N releases drawn as `javelin spread` draws them (the same counter-based normal
 * numbers, so the same releases for the same seed) and prints their statistics, or with --draws every draw
 * as CSV, in the columns of `javelin spread --draws`. The release flags are the program's: --speed (VN), --angle, --attack, --pitch-rate, --height,
 * --wind, with the same defaults; the air is the default (rho 1.20 kg/m^3, g 9.81 m/s^2, a uniform wind) and
 * the step the default 50 ms.
 *
 * MODEL.flat is a model flattened by benches/yardstick/flatten.py from models/NAME.toml, so that this file
 * needs no TOML parser. tests/suite/yardstick.rs checks this program against `javelin map` and `javelin
 * spread`: it is the same model because the ranges agree, not because the code looks alike.
 */

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* docs/flight-model.md, "The equations": standard gravity and the default air. */
#define G_MPS2 9.81
#define RHO_DEFAULT 1.20
/* The default RK4 step and the flight's time limit (docs/flight-model.md, "The landing"). */
#define DT_S 0.05
#define MAX_TIME_S 60.0
/* A flight past these is unphysical and ends with an error (docs/bad-input.md). */
#define MAX_SPEED_MPS 200.0
#define MAX_PITCH_RATE_DPS 10000.0
/* The landing search's tolerance on the lower end's height, m (docs/flight-model.md, "The landing"). */
#define CONTACT_TOLERANCE_M 1e-9

#define MAX_TABLES 8
#define MAX_ROWS 1024

/* ---------------------------------------------------------------------------------------------------------
 * The model (docs/models.md, "The TOML format"): the javelin, its reference values and its tables.
 * ------------------------------------------------------------------------------------------------------- */

typedef struct {
    double airspeed_mps;
    int n;
    double alpha_rad[MAX_ROWS];
    double cl[MAX_ROWS], cd[MAX_ROWS], cm[MAX_ROWS];
    /* 1 / the spacing of alpha when it is uniform (to 1e-12 relative), else 0: a direct index. */
    double inv_uniform_step;
} Table;

typedef struct {
    char name[256];
    double mass_kg, length_m, cg_from_tip_m, pitch_inertia_kgm2;
    double area_m2, ref_len_m, moment_ref_from_tip_m, cmq;
    int symmetric;
    int ntables;
    Table tables[MAX_TABLES];
} Model;

typedef struct {
    double cl, cd, cm;
} Coefficients;

/* Says what is wrong with the model file, where, and stops (nothing has been written yet). */
static void bad_model(const char *path, int line, const char *what) {
    fprintf(stderr, "error: %s:%d: %s\n", path, line, what);
    exit(1);
}

/* The next line of the file that is not blank or a comment, without its newline; 0 at the end. */
static int next_line(FILE *f, char *buf, size_t size, int *line) {
    while (fgets(buf, (int)size, f)) {
        ++*line;
        buf[strcspn(buf, "\r\n")] = 0;
        const char *p = buf + strspn(buf, " \t");
        if (*p && *p != '#')
            return 1;
    }
    return 0;
}

/* Reads `count` numbers after the word `key` on the next line, each a whole finite number. */
static void read_numbers(FILE *f, const char *path, int *line, const char *key, double *out, int count) {
    char buf[1024], msg[1200];
    if (!next_line(f, buf, sizeof buf, line)) {
        snprintf(msg, sizeof msg, "the file ends where `%s` was expected", key);
        bad_model(path, *line, msg);
    }
    size_t k = strlen(key);
    if (strncmp(buf, key, k) != 0 || (buf[k] != ' ' && buf[k] != '\t')) {
        snprintf(msg, sizeof msg, "expected `%s` and %d number(s), found `%.200s`", key, count, buf);
        bad_model(path, *line, msg);
    }
    char *p = buf + k;
    for (int i = 0; i < count; i++) {
        char *end;
        errno = 0;
        out[i] = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(out[i])) {
            snprintf(msg, sizeof msg, "`%s`: expected %d finite number(s), found `%.200s`", key, count, buf + k);
            bad_model(path, *line, msg);
        }
        p = end;
    }
    p += strspn(p, " \t");
    if (*p) {
        snprintf(msg, sizeof msg, "`%s`: expected %d number(s), found more: `%.200s`", key, count, p);
        bad_model(path, *line, msg);
    }
}

static double read_number(FILE *f, const char *path, int *line, const char *key) {
    double v;
    read_numbers(f, path, line, key, &v, 1);
    return v;
}

/* The same rule as the program's SpeedTable::new: uniform when every spacing is the mean one to 1e-12. */
static double inv_uniform_step(const Table *t) {
    int n = t->n;
    double step = (t->alpha_rad[n - 1] - t->alpha_rad[0]) / (n - 1);
    for (int i = 1; i < n; i++)
        if (fabs((t->alpha_rad[i] - t->alpha_rad[i - 1]) - step) > 1e-12 * fabs(step))
            return 0.0;
    return 1.0 / step;
}

/* Reads a model flattened by flatten.py. The program has checked the model itself (src/table.rs); this
 * checks what the flight below relies on: sizes above zero, tables of increasing alpha and airspeed. */
static void read_model(const char *path, Model *m) {
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "error: %s: %s (a model from flatten.py was expected)\n", path, strerror(errno));
        exit(1);
    }
    char buf[1024];
    int line = 0;
    if (!next_line(f, buf, sizeof buf, &line) || strncmp(buf, "name ", 5) != 0)
        bad_model(path, line, "expected `name NAME` first (is this a file from flatten.py?)");
    snprintf(m->name, sizeof m->name, "%.255s", buf + 5);
    m->mass_kg = read_number(f, path, &line, "mass_kg");
    m->length_m = read_number(f, path, &line, "length_m");
    m->cg_from_tip_m = read_number(f, path, &line, "cg_from_tip_m");
    m->pitch_inertia_kgm2 = read_number(f, path, &line, "pitch_inertia_kgm2");
    m->area_m2 = read_number(f, path, &line, "reference_area_m2");
    m->ref_len_m = read_number(f, path, &line, "reference_length_m");
    m->moment_ref_from_tip_m = read_number(f, path, &line, "moment_reference_from_tip_m");
    m->cmq = read_number(f, path, &line, "pitch_damping_cmq");
    m->symmetric = read_number(f, path, &line, "symmetric") != 0.0;
    if (!(m->mass_kg > 0 && m->length_m > 0 && m->pitch_inertia_kgm2 > 0 && m->area_m2 > 0 && m->ref_len_m > 0 &&
          m->cg_from_tip_m > 0 && m->cg_from_tip_m < m->length_m))
        bad_model(path, line, "the mass, inertia, length, reference sizes must be above 0, the CG on the javelin");
    double nt = read_number(f, path, &line, "tables");
    if (!(nt >= 1 && nt <= MAX_TABLES && nt == floor(nt)))
        bad_model(path, line, "`tables`: expected 1 to 8 tables");
    m->ntables = (int)nt;
    for (int ti = 0; ti < m->ntables; ti++) {
        Table *t = &m->tables[ti];
        double head[2];
        read_numbers(f, path, &line, "table", head, 2);
        if (!(head[1] >= 2 && head[1] <= MAX_ROWS && head[1] == floor(head[1])))
            bad_model(path, line, "`table`: expected its airspeed and 2 to 1024 rows");
        if (ti > 0 && !(head[0] > m->tables[ti - 1].airspeed_mps))
            bad_model(path, line, "`table`: tables must come in strictly increasing airspeed");
        t->airspeed_mps = head[0];
        t->n = (int)head[1];
        for (int i = 0; i < t->n; i++) {
            double p[4];
            read_numbers(f, path, &line, "point", p, 4);
            /* The program's degrees to radians (f64::to_radians): the same double. */
            t->alpha_rad[i] = p[0] * DEG;
            t->cl[i] = p[1];
            t->cd[i] = p[2];
            t->cm[i] = p[3];
            if (i > 0 && !(t->alpha_rad[i] > t->alpha_rad[i - 1]))
                bad_model(path, line, "`point`: alpha must increase down a table");
        }
        t->inv_uniform_step = inv_uniform_step(t);
    }
    if (next_line(f, buf, sizeof buf, &line))
        bad_model(path, line, "more lines than the tables announced");
    fclose(f);
}

/* ---------------------------------------------------------------------------------------------------------
 * The table lookup (docs/models.md): linear in alpha, clamped to the table's ends; linear in airspeed
 * between tables, clamped outside them; a symmetric table gives alpha >= 0, CL and CM odd, CD even.
 * ------------------------------------------------------------------------------------------------------- */

/* One table at alpha (already >= 0 for a symmetric model). */
static Coefficients table_at(const Table *t, double alpha) {
    const double *a = t->alpha_rad;
    int last = t->n - 1;
    Coefficients c;
    if (alpha <= a[0]) {
        c.cl = t->cl[0], c.cd = t->cd[0], c.cm = t->cm[0];
        return c;
    }
    if (alpha >= a[last]) {
        c.cl = t->cl[last], c.cd = t->cd[last], c.cm = t->cm[last];
        return c;
    }
    int k;
    double s;
    if (t->inv_uniform_step > 0.0) {
        double pos = (alpha - a[0]) * t->inv_uniform_step;
        k = (int)pos;
        if (k > last - 1)
            k = last - 1;
        s = pos - k;
    } else {
        int lo = 0, hi = last; /* a[lo] < alpha < a[hi]: bisect to neighbours */
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (a[mid] <= alpha)
                lo = mid;
            else
                hi = mid;
        }
        k = lo;
        s = (alpha - a[k]) / (a[k + 1] - a[k]);
    }
    c.cl = t->cl[k] + s * (t->cl[k + 1] - t->cl[k]);
    c.cd = t->cd[k] + s * (t->cd[k + 1] - t->cd[k]);
    c.cm = t->cm[k] + s * (t->cm[k + 1] - t->cm[k]);
    return c;
}

/* CL, CD and CM at alpha (rad, in (-pi, pi]) and air speed V (m/s). */
static Coefficients coefficients(const Model *m, double alpha, double v) {
    double sign = 1.0;
    if (m->symmetric && alpha < 0.0)
        alpha = -alpha, sign = -1.0;
    const Table *t = m->tables;
    int n = m->ntables;
    Coefficients c;
    if (n == 1 || v <= t[0].airspeed_mps) {
        c = table_at(&t[0], alpha);
    } else if (v >= t[n - 1].airspeed_mps) {
        c = table_at(&t[n - 1], alpha);
    } else {
        int i = 1;
        while (t[i].airspeed_mps <= v)
            i++;
        double s = (v - t[i - 1].airspeed_mps) / (t[i].airspeed_mps - t[i - 1].airspeed_mps);
        Coefficients lo = table_at(&t[i - 1], alpha), hi = table_at(&t[i], alpha);
        c.cl = lo.cl + s * (hi.cl - lo.cl);
        c.cd = lo.cd + s * (hi.cd - lo.cd);
        c.cm = lo.cm + s * (hi.cm - lo.cm);
    }
    c.cl *= sign;
    c.cm *= sign;
    return c;
}

/* ---------------------------------------------------------------------------------------------------------
 * The equations (docs/flight-model.md, "The equations"): the state is (x, z, theta, u, w, q).
 * ------------------------------------------------------------------------------------------------------- */

enum { X, Z, THETA, U, W, Q };

typedef struct {
    const Model *model;
    double rho, g;
    double wind_mps; /* at 1 m; the wind is uniform */
} Flight;

/* alpha = theta - psi_a wrapped to (-pi, pi]. */
static double wrap_angle(double a) {
    if (a > -PI && a <= PI)
        return a;
    if (a > PI && a <= 3.0 * PI)
        return a - 2.0 * PI;
    if (a <= -PI && a > -3.0 * PI)
        return a + 2.0 * PI;
    double r = fmod(a, 2.0 * PI);
    if (r < 0)
        r += 2.0 * PI;
    return r > PI ? r - 2.0 * PI : r;
}

/* The air-relative velocity (ua, w), the air speed V, psi_a and alpha. */
typedef struct {
    double ua, w, v, psi_a, alpha;
} Air;

static Air air_of(const Flight *f, const double y[6]) {
    Air a;
    a.ua = y[U] - f->wind_mps;
    a.w = y[W];
    a.v = sqrt(a.ua * a.ua + a.w * a.w);
    a.psi_a = atan2(a.w, a.ua);
    a.alpha = wrap_angle(y[THETA] - a.psi_a);
    return a;
}

/* Lift, drag and the pitching moment about the CG:
 *   L = qbar S CL,  D = qbar S CD,  N = L cos(alpha) + D sin(alpha),
 *   M = qbar S l CM + N (x_cg - x_ref) + qbar S l Cmq q l / (2 V). */
typedef struct {
    double lift, drag, moment;
} Loads;

static Loads loads_of(const Flight *f, const Air *a, double q) {
    const Model *m = f->model;
    Loads o = {0.0, 0.0, 0.0};
    if (a->v <= 1e-9) /* below 1e-9 m/s the air exerts nothing */
        return o;
    Coefficients c = coefficients(m, a->alpha, a->v);
    double qbar = 0.5 * f->rho * a->v * a->v;
    double qs = qbar * m->area_m2, l = m->ref_len_m;
    o.lift = qs * c.cl;
    o.drag = qs * c.cd;
    double normal = o.lift * cos(a->alpha) + o.drag * sin(a->alpha);
    o.moment = qs * l * c.cm + normal * (m->cg_from_tip_m - m->moment_ref_from_tip_m) +
               qs * l * m->cmq * q * l / (2.0 * a->v);
    return o;
}

/* The right-hand side: du/dt = (-D cos psi_a - L sin psi_a) / m, dw/dt = (L cos psi_a - D sin psi_a) / m - g,
 * dq/dt = M / I_y, dx/dt = u, dz/dt = w, d(theta)/dt = q. */
static void rates(const Flight *f, const double y[6], double dy[6]) {
    const Model *m = f->model;
    Air a = air_of(f, y);
    Loads o = loads_of(f, &a, y[Q]);
    double cp = cos(a.psi_a), sp = sin(a.psi_a);
    dy[X] = y[U];
    dy[Z] = y[W];
    dy[THETA] = y[Q];
    dy[U] = (-o.drag * cp - o.lift * sp) / m->mass_kg;
    dy[W] = (o.lift * cp - o.drag * sp) / m->mass_kg - f->g;
    dy[Q] = o.moment / m->pitch_inertia_kgm2;
}

/* One classic RK4 step of size h from y (docs/flight-model.md: L, D and M at all four stages). */
static void rk4(const Flight *f, const double y[6], double h, double out[6]) {
    double k1[6], k2[6], k3[6], k4[6], s[6];
    rates(f, y, k1);
    for (int i = 0; i < 6; i++)
        s[i] = y[i] + 0.5 * h * k1[i];
    rates(f, s, k2);
    for (int i = 0; i < 6; i++)
        s[i] = y[i] + 0.5 * h * k2[i];
    rates(f, s, k3);
    for (int i = 0; i < 6; i++)
        s[i] = y[i] + h * k3[i];
    rates(f, s, k4);
    for (int i = 0; i < 6; i++)
        out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* ---------------------------------------------------------------------------------------------------------
 * The release (docs/flight-model.md, "The release") and the inputs' hard limits (docs/inputs.md).
 * ------------------------------------------------------------------------------------------------------- */

/* The six release variables in the program's order (its Var::ALL): the spread's draws are numbered so. */
enum { SPEED, ANGLE, ATTACK, PITCH_RATE, HEIGHT, WIND, NVARS };
static const char *VAR_KEY[NVARS] = {"speed", "angle", "attack", "pitch-rate", "height", "wind"};
static const char *VAR_UNIT[NVARS] = {"mps", "deg", "deg", "dps", "m", "mps"};
static const double VAR_DEFAULT[NVARS] = {30.0, 35.0, 0.0, 0.0, 1.8, 0.0};
/* The hard limits of help/inputs.toml; the speed's lower limit itself is refused. */
static const double VAR_LIMIT[NVARS][2] = {{0, 50}, {-10, 80}, {-60, 60}, {-1000, 1000}, {0.2, 4}, {-30, 30}};

typedef struct {
    double v[NVARS]; /* VN m/s, psi(0) deg, alpha_K(0) deg, q(0) deg/s, z(0) m, wind m/s */
} Release;

static int within_limits(const Release *r) {
    for (int k = 0; k < NVARS; k++) {
        double x = r->v[k], lo = VAR_LIMIT[k][0], hi = VAR_LIMIT[k][1];
        if (!(x <= hi && (k == SPEED ? x > lo : x >= lo)))
            return 0;
    }
    return 1;
}

/* The speed/angle relation: VK(0) = VN - 0.02825 (psi(0) - 35) - 0.00223 (psi(0)^2 - 35^2). */
static double release_speed(const Release *r) {
    double vn = r->v[SPEED], psi = r->v[ANGLE];
    return vn - 0.02825 * (psi - 35.0) - 0.00223 * (psi * psi - 35.0 * 35.0);
}

/* The heights of the tip and tail: z + d_f sin(theta) and z - d_b sin(theta). */
static void end_heights(const Model *m, const double y[6], double *tip, double *tail) {
    double s = sin(y[THETA]);
    *tip = y[Z] + m->cg_from_tip_m * s;
    *tail = y[Z] - (m->length_m - m->cg_from_tip_m) * s;
}

static double lowest_end(const Model *m, const double y[6]) {
    double tip, tail;
    end_heights(m, y, &tip, &tail);
    return tip < tail ? tip : tail;
}

/* ---------------------------------------------------------------------------------------------------------
 * The landing (docs/flight-model.md, "The landing"): the first contact of tip or tail with the ground, inside
 * the last step, by the program's search: Illinois regula falsi on the lower end's height after an RK4 step
 * of size h from the step's start, to a nanometre, the first trial at the root of the cubic Hermite of that
 * height over the step.
 * ------------------------------------------------------------------------------------------------------- */

/* The root in (0, dt) of the cubic Hermite through the lower end's height p and its rate at both ends of the
 * step (w + d cos(theta) q, d = d_f for the tip, -d_b for the tail), by Newton; -1 when it does not settle. */
static double hermite_root(const Model *m, const double y0[6], const double y1[6], double dt) {
    double tip0, tail0, tip1, tail1;
    end_heights(m, y0, &tip0, &tail0);
    end_heights(m, y1, &tip1, &tail1);
    double d, p0, p1;
    if (tip1 <= tail1)
        d = m->cg_from_tip_m, p0 = tip0, p1 = tip1;
    else
        d = -(m->length_m - m->cg_from_tip_m), p0 = tail0, p1 = tail1;
    double m0 = (y0[W] + d * cos(y0[THETA]) * y0[Q]) * dt, m1 = (y1[W] + d * cos(y1[THETA]) * y1[Q]) * dt;
    double s = 0.5;
    if (p0 != p1)
        s = fmin(fmax(p0 / (p0 - p1), 0.0), 1.0);
    double ps = 0.0;
    for (int i = 0; i < 8; i++) {
        double s2 = s * s, s3 = s2 * s;
        ps = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
        double dp = (6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1;
        if (dp == 0.0 || !isfinite(dp))
            return -1.0;
        double next = s - ps / dp;
        int done = fabs(next - s) < 1e-12;
        s = next;
        if (done)
            break;
    }
    double s2 = s * s, s3 = s2 * s;
    ps = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
    return (s > 0.0 && s < 1.0 && fabs(ps) < 1e-6) ? s * dt : -1.0;
}

typedef enum { LANDED, REFUSED, FAILED } Status;
typedef struct {
    Status status;
    double range_m;
    int tip_first;
} Landing;

/* The contact inside the step from y (below the ground's height at its end is y1) of size dt. */
static Status contact(const Flight *f, const double y[6], const double y1[6], double dt, Landing *out) {
    const Model *m = f->model;
    double a = 0.0, fa = lowest_end(m, y), b = dt, fb = lowest_end(m, y1);
    double sb[6], sc[6];
    memcpy(sb, y1, sizeof sb);
    int side = 0;
    double first = hermite_root(m, y, y1, dt);
    for (int trials = 0; trials < 100; trials++) {
        if (fabs(fb) < CONTACT_TOLERANCE_M || b - a < 1e-13)
            break;
        double c = first >= 0.0 ? first : (a * fb - b * fa) / (fb - fa);
        first = -1.0;
        if (!(c > a && c < b))
            c = 0.5 * (a + b);
        rk4(f, y, c, sc);
        double fc = lowest_end(m, sc);
        if (!isfinite(fc))
            return FAILED;
        if (fc >= CONTACT_TOLERANCE_M) {
            a = c, fa = fc; /* still above the ground */
            if (side == -1)
                fb *= 0.5; /* Illinois: the end that sticks has its height halved */
            side = -1;
        } else {
            b = c, fb = fc;
            memcpy(sb, sc, sizeof sb);
            if (side == 1)
                fa *= 0.5;
            side = 1;
        }
    }
    double tip, tail, ct = cos(sb[THETA]);
    end_heights(m, sb, &tip, &tail);
    out->tip_first = tip <= tail;
    out->range_m = out->tip_first ? sb[X] + m->cg_from_tip_m * ct : sb[X] - (m->length_m - m->cg_from_tip_m) * ct;
    return LANDED;
}

/* One release flown to its first contact. Refused: outside the hard limits, no speed, part of the javelin at
 * or below the ground at release, or down behind the thrower; failed: not finite, unphysical, no landing. */
static Landing fly(const Model *m, const Release *r) {
    Landing out = {REFUSED, 0.0, 0};
    if (!within_limits(r))
        return out;
    double vk = release_speed(r);
    if (!(vk > 0.0))
        return out;
    double psi = r->v[ANGLE] * DEG;
    double y[6] = {0.0, r->v[HEIGHT], psi + r->v[ATTACK] * DEG, vk * cos(psi), vk * sin(psi), r->v[PITCH_RATE] * DEG};
    if (lowest_end(m, y) <= 0.0)
        return out;
    Flight f = {m, RHO_DEFAULT, G_MPS2, r->v[WIND]};
    int max_steps = (int)ceil(MAX_TIME_S / DT_S);
    out.status = FAILED;
    for (int step = 0; step < max_steps; step++) {
        double y1[6];
        rk4(&f, y, DT_S, y1);
        for (int i = 0; i < 6; i++)
            if (!isfinite(y1[i]))
                return out;
        if (sqrt(y1[U] * y1[U] + y1[W] * y1[W]) > MAX_SPEED_MPS || fabs(y1[Q] / DEG) > MAX_PITCH_RATE_DPS)
            return out;
        if (lowest_end(m, y1) <= 0.0) {
            out.status = contact(&f, y, y1, DT_S, &out);
            if (out.status == LANDED && out.range_m < 0.0)
                out.status = REFUSED;
            return out;
        }
        memcpy(y, y1, sizeof y);
    }
    return out;
}

/* ---------------------------------------------------------------------------------------------------------
 * The spread's draws (docs/variability.md): the standard normal deviate of draw i, variable k, for a seed,
 * by Box-Muller on two counter-based uniforms (SplitMix64's finaliser): the program's numbers exactly.
 * ------------------------------------------------------------------------------------------------------- */

static uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double unit(uint64_t bits) {
    return ((double)(bits >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static double normal(uint64_t seed, uint64_t index, uint64_t k) {
    uint64_t base = mix(seed ^ mix((index * 0x9e3779b97f4a7c15ULL) ^ mix(k + 0x632be59bd9b4e019ULL)));
    double u1 = unit(mix(base)), u2 = unit(mix(base ^ 0xd6e8feb86659fd93ULL));
    return sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

/* ---------------------------------------------------------------------------------------------------------
 * The command line.
 * ------------------------------------------------------------------------------------------------------- */

static void usage(const char *why) {
    fprintf(stderr,
            "error: %s\n"
            "usage: javelin-yard map MODEL.flat [--x VAR:FROM:TO:N] [--y VAR:FROM:TO:N] [release flags] [--precise]\n"
            "       javelin-yard flights MODEL.flat N [release flags] [--sd VAR=SD]... [--seed S] [--draws]\n"
            "release flags: --speed --angle --attack --pitch-rate --height --wind (the program's defaults)\n"
            "VAR: speed, angle, attack, pitch-rate, height, wind\n",
            why);
    exit(2);
}

static int var_of(const char *s, size_t len) {
    for (int k = 0; k < NVARS; k++)
        if (strlen(VAR_KEY[k]) == len && strncmp(s, VAR_KEY[k], len) == 0)
            return k;
    return -1;
}

static double parse_number(const char *s, const char *flag) {
    char *end, msg[300];
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno == ERANGE || !isfinite(v)) {
        snprintf(msg, sizeof msg, "%s: expected a number, found '%.200s'", flag, s);
        usage(msg);
    }
    return v;
}

typedef struct {
    int var;
    double from, to;
    int n;
} Axis;

/* VAR:FROM:TO:N, as `javelin map` takes it. */
static Axis parse_axis(const char *s, const char *flag) {
    char msg[300], from[64], to[64];
    Axis a;
    const char *c1 = strchr(s, ':');
    int var = c1 ? var_of(s, (size_t)(c1 - s)) : -1;
    int n = 0, used = 0;
    if (var < 0 || sscanf(c1 + 1, "%63[^:]:%63[^:]:%d%n", from, to, &n, &used) != 3 || c1[1 + used] || n < 2 ||
        n > 1001) {
        snprintf(msg, sizeof msg, "%s: expected VAR:FROM:TO:N with N 2 to 1001, found '%.200s'", flag, s);
        usage(msg);
    }
    a.var = var;
    a.from = parse_number(from, flag);
    a.to = parse_number(to, flag);
    a.n = n;
    return a;
}

/* The i-th value of an axis, as the program's Axis::value computes it. */
static double axis_value(const Axis *a, int i) {
    return a->from + (a->to - a->from) * i / (a->n - 1);
}

/* The map: a row of x a value of y, the CSV `javelin map` prints. */
static void map(const Model *m, const Release *base, Axis x, Axis y, int precise) {
    if (x.var == y.var)
        usage("--x and --y must be different variables");
    printf("%s_%s,%s_%s,range_m,first_contact\n", VAR_KEY[x.var], VAR_UNIT[x.var], VAR_KEY[y.var], VAR_UNIT[y.var]);
    for (int j = 0; j < y.n; j++) {
        for (int i = 0; i < x.n; i++) {
            Release r = *base;
            r.v[x.var] = axis_value(&x, i);
            r.v[y.var] = axis_value(&y, j);
            Landing l = fly(m, &r);
            printf("%.11g,%.11g,", r.v[x.var], r.v[y.var]);
            if (l.status == LANDED)
                printf(precise ? "%.17g,%s\n" : "%.4f,%s\n", l.range_m, l.tip_first ? "tip" : "tail");
            else
                printf(",\n");
        }
    }
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Linear interpolation between the order statistics of sorted values. */
static double quantile(const double *sorted, size_t n, double p) {
    if (n == 0)
        return NAN;
    double pos = p * (double)(n - 1);
    size_t k = (size_t)pos;
    if (k + 1 >= n)
        return sorted[n - 1];
    return sorted[k] + (pos - (double)k) * (sorted[k + 1] - sorted[k]);
}

/* N releases drawn around `base` as the spread draws them, flown; their statistics, or every draw. */
static void flights(const Model *m, const Release *base, long n, const double sd[NVARS], uint64_t seed,
                    int draws) {
    double *ranges = malloc(sizeof(double) * (size_t)n);
    if (!ranges) {
        fprintf(stderr, "error: no memory for %ld flights\n", n);
        exit(1);
    }
    size_t landed = 0, tip = 0, refused = 0, failed = 0;
    double score = 0.0;
    if (draws)
        printf("index,speed_mps,angle_deg,attack_deg,pitch_rate_dps,height_m,wind_mps,range_m,first_contact,status\n");
    for (long i = 0; i < n; i++) {
        Release r = *base;
        for (int k = 0; k < NVARS; k++)
            if (sd[k] > 0.0)
                r.v[k] = base->v[k] + sd[k] * normal(seed, (uint64_t)i, (uint64_t)k);
        Landing l = fly(m, &r);
        if (l.status == LANDED) {
            ranges[landed++] = l.range_m;
            tip += (size_t)l.tip_first;
            score += l.tip_first ? l.range_m : 0.0;
        } else {
            refused += l.status == REFUSED;
            failed += l.status == FAILED;
        }
        if (draws) {
            /* The columns of `javelin spread --draws`: the release as drawn, the range, the first contact. */
            printf("%ld", i);
            for (int k = 0; k < NVARS; k++)
                printf(",%.17g", r.v[k]);
            const char *end = l.tip_first ? "tip" : "tail";
            if (l.status == LANDED)
                printf(",%.17g,%s,%s\n", l.range_m, end, end);
            else
                printf(",,,%s\n", l.status == REFUSED ? "refused" : "failed");
        }
    }
    double mean = 0.0, ss = 0.0;
    for (size_t i = 0; i < landed; i++)
        mean += ranges[i];
    mean /= landed ? (double)landed : 1.0;
    for (size_t i = 0; i < landed; i++)
        ss += (ranges[i] - mean) * (ranges[i] - mean);
    qsort(ranges, landed, sizeof(double), by_value);
    FILE *o = draws ? stderr : stdout;
    fprintf(o, "%s: %ld draws, seed %llu\n", m->name, n, (unsigned long long)seed);
    fprintf(o, "range m  mean %.2f  sd %.2f  p05 %.2f  p50 %.2f  p95 %.2f\n", mean,
            landed > 1 ? sqrt(ss / (double)(landed - 1)) : 0.0, quantile(ranges, landed, 0.05),
            quantile(ranges, landed, 0.5), quantile(ranges, landed, 0.95));
    fprintf(o, "P(valid) %.4f  refused %.4f  failed %.4f  score %.2f m\n", (double)tip / (double)n,
            (double)refused / (double)n, (double)failed / (double)n, score / (double)n);
    free(ranges);
}

int main(int argc, char **argv) {
    if (argc < 3)
        usage("a mode (map or flights) and a model file are needed");
    const char *mode = argv[1];
    int is_map = strcmp(mode, "map") == 0, is_flights = strcmp(mode, "flights") == 0;
    if (!is_map && !is_flights)
        usage("the mode is map or flights");
    static Model model;
    int arg = 3;
    long n = 0;
    if (is_flights) {
        if (argc < 4)
            usage("flights: the number of flights is needed");
        double nf = parse_number(argv[3], "N");
        if (!(nf >= 1 && nf <= 10000000 && nf == floor(nf)))
            usage("flights: N must be a whole number, 1 to 10 000 000");
        n = (long)nf;
        arg = 4;
    }
    Release base;
    memcpy(base.v, VAR_DEFAULT, sizeof base.v);
    Axis x = {ANGLE, 20.0, 50.0, 101}, y = {ATTACK, -10.0, 20.0, 101};
    double sd[NVARS] = {0.3, 2.0, 3.0, 5.0, 0.0, 0.0}; /* the bench's variability, unless --sd is given */
    int sd_given = 0, precise = 0, draws = 0;
    uint64_t seed = 1;
    for (; arg < argc; arg++) {
        const char *a = argv[arg];
        int k = strncmp(a, "--", 2) == 0 ? var_of(a + 2, strlen(a + 2)) : -1;
        if (strcmp(a, "--precise") == 0 && is_map) {
            precise = 1;
        } else if (strcmp(a, "--draws") == 0 && is_flights) {
            draws = 1;
        } else if (arg + 1 >= argc) {
            char msg[300];
            snprintf(msg, sizeof msg, "'%.200s': unknown, or a value is missing after it", a);
            usage(msg);
        } else if (k >= 0) {
            base.v[k] = parse_number(argv[++arg], a);
        } else if (is_map && (strcmp(a, "--x") == 0 || strcmp(a, "--y") == 0)) {
            *(a[2] == 'x' ? &x : &y) = parse_axis(argv[arg + 1], a);
            arg++;
        } else if (is_flights && strcmp(a, "--sd") == 0) {
            const char *v = argv[++arg], *eq = strchr(v, '=');
            int var = eq ? var_of(v, (size_t)(eq - v)) : -1;
            if (var < 0)
                usage("--sd: expected VAR=SD, e.g. angle=2");
            if (!sd_given)
                memset(sd, 0, sizeof sd);
            sd_given = 1;
            sd[var] = parse_number(eq + 1, "--sd");
            if (sd[var] < 0)
                usage("--sd: a standard deviation is 0 or more");
        } else if (is_flights && strcmp(a, "--seed") == 0) {
            const char *v = argv[++arg];
            char *end;
            errno = 0;
            unsigned long long s = strtoull(v, &end, 10);
            if (end == v || *end || errno == ERANGE || v[0] == '-')
                usage("--seed: expected a whole number, 0 or more");
            seed = (uint64_t)s;
        } else {
            char msg[300];
            snprintf(msg, sizeof msg, "'%.200s': not a flag of %s", a, mode);
            usage(msg);
        }
    }
    read_model(argv[2], &model);
    if (is_map)
        map(&model, &base, x, y, precise);
    else
        flights(&model, &base, n, sd, seed, draws);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "error: writing the output: %s\n", strerror(errno));
        return 1;
    }
    return 0;
}
