/* FMI-neutral FMU instance; see ctrnn_instance.h. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctrnn_instance.h"

static const TwVariableInfo VARIABLES[TW_NUM_VARIABLES] = TW_VARIABLES_INIT;

/* Refuse communication steps that need more internal steps than this (a likely unit mistake). */
#define TW_MAX_SUBSTEPS 100000000.0

static const char *state_name(TwState state) {
    switch (state) {
    case TW_STATE_INSTANTIATED: return "Instantiated";
    case TW_STATE_INITIALIZATION: return "Initialization Mode";
    case TW_STATE_STEP: return "Step Mode (initialised)";
    case TW_STATE_TERMINATED: return "Terminated";
    }
    return "unknown";
}

void tw_log(const TwInstance *inst, TwStatus status, const char *fmt, ...) {
    if (!inst || !inst->log || (status < TW_ERROR && !inst->logging_on)) return;
    char message[1024];
    va_list args;
    va_start(args, fmt);
    vsnprintf(message, sizeof message, fmt, args);
    va_end(args);
    const char *category = status >= TW_ERROR ? "logStatusError" : "logAll";
    inst->log(inst->log_env, inst->instance_name, status, category, message);
}

static void load_start_values(TwInstance *inst) {
    for (int vr = 0; vr < TW_NUM_VARIABLES; vr++) inst->values[vr] = VARIABLES[vr].start;
    ctrnn_decode(&inst->values[TW_VR_GENE], (int)inst->values[TW_VR_TAU_MAP], &inst->net);
    inst->state = TW_STATE_INSTANTIATED;
    inst->first_step = 0.0;
}

TwInstance *tw_instantiate(const char *instance_name, const char *token, TwLogFn log, void *log_env,
                           int logging_on) {
    TwInstance *inst = calloc(1, sizeof *inst);
    if (!inst) return NULL;
    const char *name = instance_name ? instance_name : "";
    inst->instance_name = malloc(strlen(name) + 1);
    if (!inst->instance_name) {
        free(inst);
        return NULL;
    }
    strcpy(inst->instance_name, name);
    inst->log = log;
    inst->log_env = log_env;
    inst->logging_on = logging_on;
    if (!token || strcmp(token, TW_INSTANTIATION_TOKEN) != 0) {
        tw_log(inst, TW_ERROR, "instantiate: token %s does not match this binary's %s (wrong modelDescription.xml?)",
               token ? token : "(null)", TW_INSTANTIATION_TOKEN);
        tw_free(inst);
        return NULL;
    }
    load_start_values(inst);
    return inst;
}

void tw_free(TwInstance *inst) {
    if (!inst) return;
    free(inst->instance_name);
    free(inst);
}

TwStatus tw_check_state(TwInstance *inst, int allowed, const char *function) {
    if (inst->state & allowed) return TW_OK;
    tw_log(inst, TW_ERROR, "%s: not allowed in state %s", function, state_name(inst->state));
    return TW_ERROR;
}

TwStatus tw_reset(TwInstance *inst) {
    load_start_values(inst);
    return TW_OK;
}

TwStatus tw_setup_experiment(TwInstance *inst, double start_time, const char *function) {
    if (tw_check_state(inst, TW_STATE_INSTANTIATED, function) != TW_OK) return TW_ERROR;
    if (!isfinite(start_time)) {
        tw_log(inst, TW_ERROR, "%s: start time %g is not a finite number", function, start_time);
        return TW_ERROR;
    }
    inst->values[TW_VR_TIME] = start_time;
    return TW_OK;
}

TwStatus tw_enter_initialization(TwInstance *inst, const char *function) {
    if (tw_check_state(inst, TW_STATE_INSTANTIATED, function) != TW_OK) return TW_ERROR;
    inst->state = TW_STATE_INITIALIZATION;
    return TW_OK;
}

TwStatus tw_exit_initialization(TwInstance *inst, const char *function) {
    if (tw_check_state(inst, TW_STATE_INITIALIZATION, function) != TW_OK) return TW_ERROR;
    inst->state = TW_STATE_STEP;
    return TW_OK;
}

TwStatus tw_terminate(TwInstance *inst, const char *function) {
    if (tw_check_state(inst, TW_STATE_STEP | TW_STATE_INITIALIZATION, function) != TW_OK) return TW_ERROR;
    inst->state = TW_STATE_TERMINATED;
    return TW_OK;
}

/* Check that vr exists and has the type the caller used. */
static TwStatus check_reference(TwInstance *inst, unsigned int vr, int integer, const char *function) {
    if (vr >= TW_NUM_VARIABLES) {
        tw_log(inst, TW_ERROR, "%s: unknown value reference %u (this FMU has 0..%d)", function, vr,
               TW_NUM_VARIABLES - 1);
        return TW_ERROR;
    }
    if (VARIABLES[vr].is_integer != integer) {
        tw_log(inst, TW_ERROR, "%s: value reference %u (%s) is %s variable", function, vr, VARIABLES[vr].name,
               VARIABLES[vr].is_integer ? "an integer" : "a real");
        return TW_ERROR;
    }
    return TW_OK;
}

/* Compute the variables that are functions of the state: outputs, delta, out. */
static void update_derived(TwInstance *inst) {
    double *v = inst->values;
    double current[CTRNN_HIDDEN];
    ctrnn_input_current(&inst->net, v[TW_VR_SLOPE_SCALE] * v[TW_VR_SLOPE], current);
    ctrnn_delta(&inst->net, &v[TW_VR_Y], current, &v[TW_VR_DELTA]);
    ctrnn_out(&inst->net, &v[TW_VR_Y], &v[TW_VR_OUT]);
    for (int k = 0; k < TW_N_OUTPUT; k++) {
        double low = v[TW_VR_RANGE + 2 * k], high = v[TW_VR_RANGE + 2 * k + 1];
        v[TW_VR_OUTPUT + k] = low + (high - low) * v[TW_VR_OUT + k];
    }
}

TwStatus tw_get(TwInstance *inst, const unsigned int vr[], size_t n, double values[], int integer,
                const char *function) {
    if (n > 0 && (!vr || !values)) {
        tw_log(inst, TW_ERROR, "%s: null value reference or value array", function);
        return TW_ERROR;
    }
    for (size_t i = 0; i < n; i++)
        if (check_reference(inst, vr[i], integer, function) != TW_OK) return TW_ERROR;
    update_derived(inst);
    for (size_t i = 0; i < n; i++) values[i] = inst->values[vr[i]];
    return TW_OK;
}

static TwStatus check_value(TwInstance *inst, unsigned int vr, double value, const char *function) {
    const TwVariableInfo *info = &VARIABLES[vr];
    if (!(info->settable_in & inst->state)) {
        tw_log(inst, TW_ERROR, "%s: %s (value reference %u) cannot be set in state %s", function, info->name, vr,
               state_name(inst->state));
        return TW_ERROR;
    }
    if (!isfinite(value)) {
        tw_log(inst, TW_ERROR, "%s: %s = %g is not a finite number", function, info->name, value);
        return TW_ERROR;
    }
    if (value < info->min || value > info->max) {
        tw_log(inst, TW_ERROR, "%s: %s = %.17g is outside [%g, %g]", function, info->name, value, info->min,
               info->max);
        return TW_ERROR;
    }
    return TW_OK;
}

TwStatus tw_set(TwInstance *inst, const unsigned int vr[], size_t n, const double values[], int integer,
                const char *function) {
    if (n > 0 && (!vr || !values)) {
        tw_log(inst, TW_ERROR, "%s: null value reference or value array", function);
        return TW_ERROR;
    }
    for (size_t i = 0; i < n; i++) {
        if (check_reference(inst, vr[i], integer, function) != TW_OK) return TW_ERROR;
        if (check_value(inst, vr[i], values[i], function) != TW_OK) return TW_ERROR;
    }
    int genes_changed = 0; /* the genes or their map: the network is decoded again */
    for (size_t i = 0; i < n; i++) {
        inst->values[vr[i]] = values[i];
        genes_changed |= (vr[i] >= TW_VR_GENE && vr[i] < TW_VR_GENE + TW_N_GENE) || vr[i] == TW_VR_TAU_MAP;
    }
    if (genes_changed) ctrnn_decode(&inst->values[TW_VR_GENE], (int)inst->values[TW_VR_TAU_MAP], &inst->net);
    return TW_OK;
}

TwStatus tw_get_integers(TwInstance *inst, const unsigned int vr[], size_t n, int values[], const char *function) {
    for (size_t i = 0; i < n; i++) {
        double value;
        if (tw_get(inst, &vr[i], 1, &value, 1, function) != TW_OK) return TW_ERROR;
        values[i] = (int)value;
    }
    return TW_OK;
}

TwStatus tw_set_integers(TwInstance *inst, const unsigned int vr[], size_t n, const int values[],
                         const char *function) {
    for (size_t i = 0; i < n; i++) {
        double value = values[i];
        if (tw_set(inst, &vr[i], 1, &value, 1, function) != TW_OK) return TW_ERROR;
    }
    return TW_OK;
}

TwStatus tw_no_variables_of_type(TwInstance *inst, const unsigned int vr[], size_t n, const char *type,
                                 const char *function) {
    if (n == 0) return TW_OK;
    tw_log(inst, TW_ERROR, "%s: unknown value reference %u (this FMU has no %s variables)", function,
           vr ? vr[0] : 0u, type);
    return TW_ERROR;
}

TwStatus tw_do_step(TwInstance *inst, double t, double dt, const char *function) {
    if (tw_check_state(inst, TW_STATE_STEP, function) != TW_OK) return TW_ERROR;
    double *v = inst->values;
    if (!isfinite(t) || !isfinite(dt) || dt <= 0.0) {
        tw_log(inst, TW_ERROR, "%s: communication point %g and step size %g must be finite, step size > 0",
               function, t, dt);
        return TW_ERROR;
    }
    if (dt / v[TW_VR_H] > TW_MAX_SUBSTEPS) {
        tw_log(inst, TW_ERROR, "%s: step size %g needs more than %.0f internal steps of %g s", function, dt,
               TW_MAX_SUBSTEPS, v[TW_VR_H]);
        return TW_ERROR;
    }
    /* A master that forms each step as the difference of two points of its time grid (fmpy, libcosim)
     * passes 0.01, then 0.009999999999999998, 0.010000000000000002, ...: a step within
     * TW_STEP_TOLERANCE of the first one is taken as the first, so the network takes the same internal
     * steps, to the bit, as under a master with one fixed step (tailwalker's own). */
    if (inst->first_step == 0.0) {
        inst->first_step = dt;
    } else if (fabs(dt - inst->first_step) <= TW_STEP_TOLERANCE) {
        dt = inst->first_step;
    }
    double y[CTRNN_HIDDEN] = {v[TW_VR_Y], v[TW_VR_Y + 1]};
    ctrnn_advance(&inst->net, y, v[TW_VR_SLOPE_SCALE] * v[TW_VR_SLOPE], dt, v[TW_VR_H], (int)v[TW_VR_INTEGRATOR]);
    if (!isfinite(y[0]) || !isfinite(y[1])) {
        tw_log(inst, TW_ERROR, "%s: the network state became non-finite (y = %g, %g) at t = %g: "
               "the internal step %g s is too large for this genome's time constants", function, y[0], y[1],
               t, v[TW_VR_H]);
        return TW_ERROR;
    }
    v[TW_VR_Y] = y[0];
    v[TW_VR_Y + 1] = y[1];
    v[TW_VR_TIME] = t + dt;
    return TW_OK;
}

TwStatus tw_unsupported(TwInstance *inst, const char *function) {
    tw_log(inst, TW_ERROR, "%s: not supported by this FMU", function);
    return TW_ERROR;
}
