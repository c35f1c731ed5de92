/* The C version of the RX-90 controller example: the robot simulated by its generated direct
 * dynamic model under the generated computed-torque controller module
 * (../generated/c/RX90_ctc_controller.h), exact parameters, RK4. With
 * Kp = w^2, Kd = 2w the error obeys e'' + 2w e' + w^2 e = 0 (guide 3.124), so
 * |e(t)| <= (|e0| + (|e0'| + w|e0|) t) exp(-w t). Exits 1 if the error leaves that bound
 * or the direct dynamic model reports a singular configuration.
 * Build: cc -std=c99 -Wall -Wextra -Werror main.c robot.c ../generated/c/RX90_ctc_controller.c
 *        ../generated/c/RX90_ddm.c -lm */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../generated/c/RX90_ctc_controller.h"
#include "robot.h"

#define RX90_N RX90_CTC_N

/* One line of the dynamic table (guide 5.4.1.2) of a rigid body: mass m, centre of mass c,
 * principal central inertia i, at the frame's origin; in the order of the names below. */
static const char *const fields[10] = {"XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"};

static void body(double m, const double c[3], const double i[3], double v[10]) {
    double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    v[0] = i[0] + m * (cc - c[0] * c[0]);
    v[1] = -m * c[0] * c[1];
    v[2] = -m * c[0] * c[2];
    v[3] = i[1] + m * (cc - c[1] * c[1]);
    v[4] = -m * c[1] * c[2];
    v[5] = i[2] + m * (cc - c[2] * c[2]);
    v[6] = m * c[0];
    v[7] = m * c[1];
    v[8] = m * c[2];
    v[9] = m;
}

/* Sets the parameter `field` of link j (XX2, FS6, ...); the law may not use it (XX1). */
static void set(RX90_ctc_params *p, const char *field, int j, double value) {
    char name[16];
    snprintf(name, sizeof name, "%s%d", field, j);
    (void)RX90_ctc_params_set(p, name, value);
}

static void reference(double t, RX90_ctc_reference *r) {
    static const double a[RX90_N] = {0.5, 0.4, 0.3, 0.6, 0.4, 0.8};
    static const double nu[RX90_N] = {1.0, 1.3, 0.7, 1.7, 2.0, 1.1};
    static const double b[RX90_N] = {0.1, -0.4, 0.5, 0.0, 0.8, -0.2};
    for (int k = 0; k < RX90_N; k++) {
        r->q[k] = a[k] * sin(nu[k] * t) + b[k];
        r->qp[k] = a[k] * nu[k] * cos(nu[k] * t);
        r->qdp[k] = -a[k] * nu[k] * nu[k] * sin(nu[k] * t);
    }
}

/* x' = f(t, x): x = (q, q'), the robot under the law. */
static void derivative(const RX90_ctc_controller *c, double t, const RX90_ctc_state *s, RX90_ctc_state *d) {
    RX90_ctc_reference r;
    double torque[RX90_N];
    reference(t, &r);
    RX90_ctc_torque(c, s, &r, torque);
    if (rx90_acceleration(&c->params, s, torque, d->qp) != 0) {
        fprintf(stderr, "the robot's direct dynamic model is singular at t = %g\n", t);
        exit(1);
    }
    for (int k = 0; k < RX90_N; k++) d->q[k] = s->qp[k];
}

static void axpy(const RX90_ctc_state *x, const RX90_ctc_state *k, double h, RX90_ctc_state *out) {
    for (int i = 0; i < RX90_N; i++) {
        out->q[i] = x->q[i] + h * k->q[i];
        out->qp[i] = x->qp[i] + h * k->qp[i];
    }
}

int main(void) {
    static const double mass[RX90_N] = {20.0, 15.0, 6.0, 4.0, 1.0, 0.5};
    static const double com[RX90_N][3] = {
        {0.0, 0.0, -0.1}, {0.2, 0.0, 0.05}, {0.02, -0.05, 0.01}, {0.0, 0.01, -0.15}, {0.0, -0.02, 0.0}, {0.0, 0.0, 0.05}};
    static const double inertia[RX90_N][3] = {{0.6, 0.6, 0.4},     {0.1, 0.5, 0.5},        {0.08, 0.05, 0.08},
                                              {0.05, 0.05, 0.01}, {0.002, 0.001, 0.002}, {0.0005, 0.0005, 0.0003}};
    static const double omega[RX90_N] = {8.0, 8.0, 10.0, 12.0, 12.0, 15.0};
    static const double e0[RX90_N] = {0.2, -0.15, 0.1, -0.3, 0.25, 0.2};
    static const double ev0[RX90_N] = {0.0, 0.5, -0.4, 0.0, 0.3, -0.6};
    RX90_ctc_controller c;
    RX90_ctc_params_default(&c.params); /* D3 = RL4 = 0.45, as the spec declares */
    c.params.G3 = -9.81;
    for (int k = 0; k < RX90_N; k++) {
        double v[10];
        body(mass[k], com[k], inertia[k], v);
        for (int f = 0; f < 10; f++) set(&c.params, fields[f], k + 1, v[f]);
        set(&c.params, "IA", k + 1, 0.5 / (k + 1));
        set(&c.params, "FV", k + 1, 1.0 + 0.2 * k);
        set(&c.params, "FS", k + 1, 0.5);
    }
    RX90_ctc_gains_critically_damped(&c.gains, omega);
    RX90_ctc_reference r;
    reference(0.0, &r);
    RX90_ctc_state x;
    for (int k = 0; k < RX90_N; k++) {
        x.q[k] = r.q[k] - e0[k];
        x.qp[k] = r.qp[k] - ev0[k];
    }
    const double dt = 1e-3;
    const int steps = 1500;
    double worst = 0.0;
    for (int step = 0; step < steps; step++) {
        double t = step * dt;
        RX90_ctc_state k1, k2, k3, k4, tmp;
        derivative(&c, t, &x, &k1);
        axpy(&x, &k1, dt / 2, &tmp);
        derivative(&c, t + dt / 2, &tmp, &k2);
        axpy(&x, &k2, dt / 2, &tmp);
        derivative(&c, t + dt / 2, &tmp, &k3);
        axpy(&x, &k3, dt, &tmp);
        derivative(&c, t + dt, &tmp, &k4);
        for (int i = 0; i < RX90_N; i++) {
            x.q[i] += dt / 6 * (k1.q[i] + 2 * k2.q[i] + 2 * k3.q[i] + k4.q[i]);
            x.qp[i] += dt / 6 * (k1.qp[i] + 2 * k2.qp[i] + 2 * k3.qp[i] + k4.qp[i]);
        }
        t += dt;
        reference(t, &r);
        for (int k = 0; k < RX90_N; k++) {
            double e = fabs(r.q[k] - x.q[k]);
            double bound = (fabs(e0[k]) + (fabs(ev0[k]) + omega[k] * fabs(e0[k])) * t) * exp(-omega[k] * t);
            if (e > bound + 1e-6) {
                printf("joint %d at t = %g: |e| = %g above the bound %g\n", k + 1, t, e, bound);
                return 1;
            }
            if (e > worst && step == steps - 1) worst = e;
        }
    }
    printf("tracking error after %g s: %.3e\n", steps * dt, worst);
    return worst < 3e-4 ? 0 : 1;
}
