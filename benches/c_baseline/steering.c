/*
 * Hand-written C baseline of frsmc-core's hot loop, for the speed comparison of
 * benches/README.md: the paper's steering run (Kuo, Huang & Yu 2009, eq. 1 and 19) at eta = 2
 * with the ocean current, FRSMC law (eqs. 5, 11, 12, 17, 18 with the boundary layer), fuzzy
 * centre-average tuner (Table 2, eqs. 14-16) updated every T = 10 steps, classic RK4 with the
 * law evaluated in every stage, h = 1 ms, 60 s. The same arithmetic as crates/frsmc-core
 * (sim.rs, integrator.rs, law.rs, tuner.rs, metrics.rs), including the on-line metrics and the
 * divergence check, so that the final state agrees with frsmc's to round-off.
 *
 * Build and run (see benches/README.md):
 *   gcc -O2 -o steering steering.c -lm && ./steering [repetitions]
 *   gcc -O3 -march=native -o steering_native steering.c -lm && ./steering_native
 * Prints the median ns per step over the repetitions and the final state with 17 digits.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define PI 3.14159265358979323846
#define N 3
#define NG 4
#define NDG 5
#define NDK 7

typedef struct {
    double a[N][N], b[N], c[N], g[N], ga_nom[N], vcur[N];
    double inv_gb, lambda, inv_phi, vc, phase;
    double ref_amp, ref_w, ref_switch, ref_hold;
    double gset[NG][3], dgset[NDG][3], dkc[NDK];
    int rules[NG][NDG];
    double sigma_scale, dsigma_scale, dk_scale, k_min, k_max;
} Model;

static void grid(double lo, double hi, int n, double out[][3]) {
    double step = (hi - lo) / (double)(n - 1);
    for (int i = 0; i < n; i++) {
        double c = lo + step * (double)i;
        out[i][0] = c - step;
        out[i][1] = c;
        out[i][2] = c + step;
    }
}

static void model_init(Model *m, double eta) {
    const double an[N][N] = {{-0.27 * 2.0, 0.40 * 2.0, 0.0}, {-0.05 * 2.0, -0.54 * 2.0, 0.0}, {0.0, 1.0, 0.0}};
    const double at[N][N] = {{-0.27 * eta, 0.40 * eta, 0.0}, {-0.05 * eta, -0.54 * eta, 0.0}, {0.0, 1.0, 0.0}};
    const double b[N] = {0.12, -0.15, 0.0}, c[N] = {0.0, 0.0, 1.0};
    const double g[N] = {0.0, -20.0 / 3.0, -266.0 / 3.0};
    double gb = 0.0;
    for (int i = 0; i < N; i++) {
        for (int j = 0; j < N; j++) m->a[i][j] = at[i][j];
        m->b[i] = b[i];
        m->c[i] = c[i];
        m->g[i] = g[i];
        gb += g[i] * b[i];
    }
    for (int j = 0; j < N; j++) { /* (A_o^T g)_j */
        double s = 0.0;
        for (int i = 0; i < N; i++) s += an[i][j] * g[i];
        m->ga_nom[j] = s;
    }
    m->inv_gb = 1.0 / gb;
    m->lambda = -980.0 / 3.0;
    m->inv_phi = 1.0 / 0.05;
    m->vcur[0] = 0.27 * eta;
    m->vcur[1] = 0.05 * eta;
    m->vcur[2] = 0.0;
    m->vc = 0.5;
    m->phase = PI / 2.0;
    m->ref_amp = PI / 4.0;
    m->ref_w = PI / 35.0;
    m->ref_switch = 35.0;
    m->ref_hold = 0.0 + 2.0 * m->ref_amp;
    grid(0.0, 1.0, NG, m->gset);
    grid(-1.0, 1.0, NDG, m->dgset);
    double dk[NDK][3];
    grid(-1.0, 1.0, NDK, dk);
    for (int i = 0; i < NDK; i++) m->dkc[i] = dk[i][1];
    const int rules[NG][NDG] = {{1, 2, 3, 4, 4}, {2, 3, 4, 4, 5}, {3, 4, 5, 5, 6}, {4, 5, 5, 5, 6}};
    for (int i = 0; i < NG; i++)
        for (int j = 0; j < NDG; j++) m->rules[i][j] = rules[i][j];
    m->sigma_scale = 1.0;
    m->dsigma_scale = 0.05;
    m->dk_scale = 0.5;
    m->k_min = 0.0;
    m->k_max = 50.0;
}

static inline double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

static inline double membership(double x, const double t[3]) {
    double a = t[0], c = t[1], b = t[2];
    if (x < a || x > b) return 0.0;
    if (x < c) return (x - a) / (c - a);
    if (x > c) return (b - x) / (b - c);
    return 1.0;
}

/* Centre average of the min-AND rules (eqs. 14-16 as intended). */
static double tuner_eval(const Model *m, double g, double dg) {
    g = clampd(g, 0.0, 1.0);
    dg = clampd(dg, -1.0, 1.0);
    double mu_dg[NDG];
    for (int j = 0; j < NDG; j++) mu_dg[j] = membership(dg, m->dgset[j]);
    double num = 0.0, den = 0.0;
    for (int i = 0; i < NG; i++) {
        double mg = membership(g, m->gset[i]);
        if (mg == 0.0) continue;
        for (int j = 0; j < NDG; j++) {
            double w = mg < mu_dg[j] ? mg : mu_dg[j];
            if (w > 0.0) {
                num += w * m->dkc[m->rules[i][j]];
                den += w;
            }
        }
    }
    return den > 0.0 ? num / den : 0.0;
}

static inline double reference(const Model *m, double t) {
    if (t <= m->ref_switch) return m->ref_amp * sin(m->ref_w * t + 1.5 * PI) + m->ref_amp;
    return m->ref_hold;
}

static inline double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* u = u_o + u_s (eqs. 11, 12, 18 with sat(sigma / Phi)). */
static inline double law(const Model *m, const double *x, double z, double yd, double k, double *sigma_out) {
    double y = dot(m->c, x);
    double sigma = dot(m->g, x) + m->lambda * z; /* x0 = 0 */
    double u_nom = -m->inv_gb * (dot(m->ga_nom, x) + m->lambda * (y - yd));
    double u_sw = -m->inv_gb * k * clampd(sigma * m->inv_phi, -1.0, 1.0);
    if (sigma_out) *sigma_out = sigma;
    return u_nom + u_sw;
}

/* x' = A x + b u + v Vc sin(pi/2 - psi) (eq. 1), z' = y - y_d. */
static inline void plant(const Model *m, const double *x, double u, double yd, double *dx, double *dz) {
    double w = m->vc * sin(m->phase - x[2]);
    for (int i = 0; i < N; i++) {
        dx[i] = m->a[i][0] * x[0] + m->a[i][1] * x[1] + m->a[i][2] * x[2] + m->b[i] * u + m->vcur[i] * w;
    }
    *dz = dot(m->c, x) - yd;
}

typedef struct {
    double iae, ise, max_abs_error, overshoot, final_error, energy, tv, max_abs_u, max_abs_sigma, settling;
} Metrics;

static int run(const Model *m, double h, long steps, int sps, double *x_out, double *z_out, double *k_out,
               Metrics *met) {
    double x[N] = {0.0, 0.0, 0.0}, z = 0.0;
    double yd = reference(m, 0.0);
    double k = 0.0, abs_sigma_prev = 0.0;
    double r_final = reference(m, (double)steps * h);
    double band = 0.02 * fabs(r_final - 0.0), last_outside = -1.0;
    double prev_ae = 0.0, prev_e2 = 0.0, prev_u = 0.0;
    Metrics mt = {0};
    for (long step = 0; step <= steps; step++) {
        double t = (double)step * h;
        if (step % sps == 0) {
            double sigma = dot(m->g, x) + m->lambda * z;
            if (step > 0) {
                double dk = m->dk_scale * tuner_eval(m, fabs(sigma) / m->sigma_scale,
                                                     (fabs(sigma) - abs_sigma_prev) / m->dsigma_scale);
                k = clampd(k + dk, m->k_min, m->k_max);
            }
            abs_sigma_prev = fabs(sigma);
        }
        double sigma1;
        double u1 = law(m, x, z, yd, k, &sigma1);
        double y = dot(m->c, x), e = y - yd, ae = fabs(e), e2 = e * e;
        if (step > 0) {
            mt.iae += 0.5 * h * (prev_ae + ae);
            mt.ise += 0.5 * h * (prev_e2 + e2);
            mt.energy += 0.5 * h * (prev_u * prev_u + u1 * u1);
            mt.tv += fabs(u1 - prev_u);
        }
        prev_ae = ae;
        prev_e2 = e2;
        prev_u = u1;
        if (ae > mt.max_abs_error) mt.max_abs_error = ae;
        if (fabs(u1) > mt.max_abs_u) mt.max_abs_u = fabs(u1);
        if (fabs(sigma1) > mt.max_abs_sigma) mt.max_abs_sigma = fabs(sigma1);
        if (y - r_final > mt.overshoot) mt.overshoot = y - r_final;
        if (fabs(y - r_final) > band) last_outside = t;
        if (step == steps) {
            mt.final_error = e;
            break;
        }

        double t_mid = ((double)step * h + (double)(step + 1) * h) * 0.5;
        double t_end = (double)(step + 1) * h;
        double yd_mid = reference(m, t_mid), yd_end = reference(m, t_end);
        double hh = 0.5 * h, xs[N], zs, u;
        double d1[N], d2[N], d3[N], d4[N], e1, e2s, e3, e4;
        plant(m, x, u1, yd, d1, &e1);
        for (int i = 0; i < N; i++) xs[i] = x[i] + d1[i] * hh;
        zs = z + e1 * hh;
        u = law(m, xs, zs, yd_mid, k, NULL);
        plant(m, xs, u, yd_mid, d2, &e2s);
        for (int i = 0; i < N; i++) xs[i] = x[i] + d2[i] * hh;
        zs = z + e2s * hh;
        u = law(m, xs, zs, yd_mid, k, NULL);
        plant(m, xs, u, yd_mid, d3, &e3);
        for (int i = 0; i < N; i++) xs[i] = x[i] + d3[i] * h;
        zs = z + e3 * h;
        u = law(m, xs, zs, yd_end, k, NULL);
        plant(m, xs, u, yd_end, d4, &e4);
        double h6 = h / 6.0;
        for (int i = 0; i < N; i++) x[i] += (d1[i] + (d2[i] + d3[i]) * 2.0 + d4[i]) * h6;
        z += (e1 + (e2s + e3) * 2.0 + e4) * h6;
        yd = yd_end;
        for (int i = 0; i < N; i++)
            if (!isfinite(x[i]) || fabs(x[i]) > 1e6) return -1;
        if (!isfinite(z)) return -1;
    }
    mt.settling = last_outside < 0.0 ? 0.0 : last_outside + h;
    for (int i = 0; i < N; i++) x_out[i] = x[i];
    *z_out = z;
    *k_out = k;
    *met = mt;
    return 0;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    int reps = argc > 1 ? atoi(argv[1]) : 21;
    if (reps < 1) reps = 1;
    Model m;
    model_init(&m, 2.0);
    const double h = 0.001;
    const long steps = 60000;
    double x[N], z, k;
    Metrics met;
    double *ns = malloc(sizeof(double) * (size_t)reps);
    for (int r = 0; r < reps; r++) {
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        if (run(&m, h, steps, 10, x, &z, &k, &met) != 0) {
            fprintf(stderr, "diverged\n");
            return 1;
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        ns[r] = ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / (double)steps;
    }
    qsort(ns, (size_t)reps, sizeof(double), cmp);
    printf("ns_per_step_median %.2f min %.2f max %.2f (reps %d, steps %ld)\n", ns[reps / 2], ns[0], ns[reps - 1], reps,
           steps);
    printf("final_state %.17g %.17g %.17g\n", x[0], x[1], x[2]);
    printf("final_z %.17g\nfinal_k %.17g\n", z, k);
    printf("max_abs_error %.17g\nmax_abs_u %.17g\ncontrol_energy %.17g\ntotal_variation %.17g\n", met.max_abs_error,
           met.max_abs_u, met.energy, met.tv);
    free(ns);
    return 0;
}
