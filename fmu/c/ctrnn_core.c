/* CTRNN model core; see ctrnn_core.h. */
#include <math.h>

#include "ctrnn_core.h"

void ctrnn_decode(const double genes[TW_NUM_GENES], int tau_map, CtrnnNet *net) {
    static const double low[TW_NUM_GENES] = TW_GENE_LOW_INIT;
    static const double high[TW_NUM_GENES] = TW_GENE_HIGH_INIT;
    static const int taus[CTRNN_HIDDEN] = {TW_GENE_TAU_1, TW_GENE_TAU_2};
    double p[TW_NUM_GENES];
    for (int i = 0; i < TW_NUM_GENES; i++) p[i] = low[i] + (high[i] - low[i]) * genes[i];
    if (tau_map == CTRNN_TAU_LOG) {
        for (int j = 0; j < CTRNN_HIDDEN; j++) {
            int i = taus[j];
            p[i] = low[i] * pow(high[i] / low[i], genes[i]);
        }
    }

    net->w_in[0] = p[TW_GENE_W_I_H1];
    net->w_in[1] = p[TW_GENE_W_I_H2];
    net->w_hh[0][0] = p[TW_GENE_W_H1_H1];
    net->w_hh[1][0] = p[TW_GENE_W_H1_H2];
    net->w_hh[0][1] = p[TW_GENE_W_H2_H1];
    net->w_hh[1][1] = p[TW_GENE_W_H2_H2];
    net->w_ho[0][0] = p[TW_GENE_W_H1_O1];
    net->w_ho[1][0] = p[TW_GENE_W_H1_O2];
    net->w_ho[2][0] = p[TW_GENE_W_H1_O3];
    net->w_ho[3][0] = p[TW_GENE_W_H1_O4];
    net->w_ho[0][1] = p[TW_GENE_W_H2_O1];
    net->w_ho[1][1] = p[TW_GENE_W_H2_O2];
    net->w_ho[2][1] = p[TW_GENE_W_H2_O3];
    net->w_ho[3][1] = p[TW_GENE_W_H2_O4];
    net->tau[0] = p[TW_GENE_TAU_1];
    net->tau[1] = p[TW_GENE_TAU_2];
    net->theta_in = p[TW_GENE_THETA_I];
    net->theta_h[0] = p[TW_GENE_THETA_H1];
    net->theta_h[1] = p[TW_GENE_THETA_H2];
    net->theta_o[0] = p[TW_GENE_THETA_O1];
    net->theta_o[1] = p[TW_GENE_THETA_O2];
    net->theta_o[2] = p[TW_GENE_THETA_O3];
    net->theta_o[3] = p[TW_GENE_THETA_O4];
    net->gain = p[TW_GENE_G];
}

double ctrnn_sigmoid(double x) {
    if (x >= 0.0) return 1.0 / (1.0 + exp(-x));
    double e = exp(x);
    return e / (1.0 + e);
}

void ctrnn_input_current(const CtrnnNet *net, double slope, double current[CTRNN_HIDDEN]) {
    double s = ctrnn_sigmoid(net->gain * slope + net->theta_in);
    current[0] = net->w_in[0] * s;
    current[1] = net->w_in[1] * s;
}

void ctrnn_delta(const CtrnnNet *net, const double y[CTRNN_HIDDEN], const double current[CTRNN_HIDDEN],
                 double delta[CTRNN_HIDDEN]) {
    double s1 = ctrnn_sigmoid(y[0] + net->theta_h[0]);
    double s2 = ctrnn_sigmoid(y[1] + net->theta_h[1]);
    delta[0] = net->w_hh[0][0] * s1 + net->w_hh[0][1] * s2 + current[0];
    delta[1] = net->w_hh[1][0] * s1 + net->w_hh[1][1] * s2 + current[1];
}

void ctrnn_out(const CtrnnNet *net, const double y[CTRNN_HIDDEN], double out[CTRNN_OUTPUTS]) {
    double s1 = ctrnn_sigmoid(y[0] + net->theta_h[0]);
    double s2 = ctrnn_sigmoid(y[1] + net->theta_h[1]);
    for (int k = 0; k < CTRNN_OUTPUTS; k++)
        out[k] = ctrnn_sigmoid(net->w_ho[k][0] * s1 + net->w_ho[k][1] * s2 + net->theta_o[k]);
}

/* dy/dt = (Delta - y) / tau (eq. 9) */
static void derivative(const CtrnnNet *net, const double y[CTRNN_HIDDEN], const double current[CTRNN_HIDDEN],
                       double dydt[CTRNN_HIDDEN]) {
    double d[CTRNN_HIDDEN];
    ctrnn_delta(net, y, current, d);
    dydt[0] = (d[0] - y[0]) / net->tau[0];
    dydt[1] = (d[1] - y[1]) / net->tau[1];
}

static void euler_step(const CtrnnNet *net, double y[CTRNN_HIDDEN], const double current[CTRNN_HIDDEN], double h) {
    double k[CTRNN_HIDDEN];
    derivative(net, y, current, k);
    y[0] = y[0] + h * k[0];
    y[1] = y[1] + h * k[1];
}

static void rk4_step(const CtrnnNet *net, double y[CTRNN_HIDDEN], const double current[CTRNN_HIDDEN], double h) {
    double a[2], b[2], c[2], d[2], t[2];
    double half = 0.5 * h;
    derivative(net, y, current, a);
    t[0] = y[0] + half * a[0];
    t[1] = y[1] + half * a[1];
    derivative(net, t, current, b);
    t[0] = y[0] + half * b[0];
    t[1] = y[1] + half * b[1];
    derivative(net, t, current, c);
    t[0] = y[0] + h * c[0];
    t[1] = y[1] + h * c[1];
    derivative(net, t, current, d);
    double sixth = h / 6.0;
    y[0] = y[0] + sixth * (a[0] + 2.0 * b[0] + 2.0 * c[0] + d[0]);
    y[1] = y[1] + sixth * (a[1] + 2.0 * b[1] + 2.0 * c[1] + d[1]);
}

int ctrnn_substeps(double dt, double h) {
    double n = ceil(dt / h - 1e-9);
    return n < 1.0 ? 1 : (int)n;
}

void ctrnn_advance(const CtrnnNet *net, double y[CTRNN_HIDDEN], double slope, double dt, double h,
                   int integrator) {
    int n = ctrnn_substeps(dt, h);
    double hs = dt / n;
    double current[CTRNN_HIDDEN];
    ctrnn_input_current(net, slope, current);
    for (int i = 0; i < n; i++) {
        if (integrator == CTRNN_RK4)
            rk4_step(net, y, current, hs);
        else
            euler_step(net, y, current, hs);
    }
}
