/* CTRNN model core: paper eqs. 8-12 and 14, fixed-step Euler and RK4. No FMI types here.
 *
 * The arithmetic is written in the same order as tailwalker/controller/network.py so that the FMU
 * and the Python reference agree to rounding. The gene layout comes from the generated ctrnn_model.h. */
#ifndef CTRNN_CORE_H
#define CTRNN_CORE_H

#include "ctrnn_model.h"

#define CTRNN_HIDDEN 2
#define CTRNN_OUTPUTS 4

/* Integrator codes (the FMU parameter "integrator"). */
enum { CTRNN_EULER = 0, CTRNN_RK4 = 1 };

/* Decoded network parameters; w_hh[i][j] is the weight from hidden j to hidden i,
 * w_ho[k][j] from hidden j to output k. */
typedef struct {
    double w_in[CTRNN_HIDDEN];
    double w_hh[CTRNN_HIDDEN][CTRNN_HIDDEN];
    double w_ho[CTRNN_OUTPUTS][CTRNN_HIDDEN];
    double tau[CTRNN_HIDDEN];
    double theta_in;
    double theta_h[CTRNN_HIDDEN];
    double theta_o[CTRNN_OUTPUTS];
    double gain;
} CtrnnNet;

/* Time-constant map codes (the FMU parameter "tau_map"). */
enum { CTRNN_TAU_LINEAR = 0, CTRNN_TAU_LOG = 1 };

/* Map genes in [0, 1] onto the physical ranges of ctrnn_model.h: linearly, except the two time
 * constants under CTRNN_TAU_LOG, which map as low * (high / low)^gene. */
void ctrnn_decode(const double genes[TW_NUM_GENES], int tau_map, CtrnnNet *net);

/* Logistic function that never overflows. */
double ctrnn_sigmoid(double x);

/* I_i = w_(I->hi) sigma(g * slope + theta_I) (eqs. 8, 10). */
void ctrnn_input_current(const CtrnnNet *net, double slope, double current[CTRNN_HIDDEN]);

/* Delta_i = sum_j w_(hj->hi) sigma(y_j + theta_hj) + I_i (eq. 14). */
void ctrnn_delta(const CtrnnNet *net, const double y[CTRNN_HIDDEN], const double current[CTRNN_HIDDEN],
                 double delta[CTRNN_HIDDEN]);

/* out_k = sigma(sum_j w_(hj->ok) sigma(y_j + theta_hj) + theta_ok) (eqs. 11, 12). */
void ctrnn_out(const CtrnnNet *net, const double y[CTRNN_HIDDEN], double out[CTRNN_OUTPUTS]);

/* Number of equal internal steps for communication step dt and nominal internal step h. */
int ctrnn_substeps(double dt, double h);

/* Advance y by dt with the slope held constant (zero-order hold). */
void ctrnn_advance(const CtrnnNet *net, double y[CTRNN_HIDDEN], double slope, double dt, double h,
                   int integrator);

#endif
