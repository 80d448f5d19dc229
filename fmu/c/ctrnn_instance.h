/* FMI-neutral FMU instance: variables, state machine, input checks and logging.
 *
 * The FMI 2 and FMI 3 wrappers are thin: they convert types and call these functions, which check
 * every value reference, value and call sequence and report problems through the log callback with
 * a message that names the function, the variable and the value. Nothing here aborts the host. */
#ifndef CTRNN_INSTANCE_H
#define CTRNN_INSTANCE_H

#include <stddef.h>

#include "ctrnn_core.h"

/* Status codes; numerically equal to fmi2Status and fmi3Status for OK..Fatal. */
typedef enum { TW_OK = 0, TW_WARNING = 1, TW_DISCARD = 2, TW_ERROR = 3, TW_FATAL = 4 } TwStatus;

/* FMU states as bits (the same bits as tailwalker/fmu/variables.py: STATE_*). */
typedef enum {
    TW_STATE_INSTANTIATED = 1,
    TW_STATE_INITIALIZATION = 2,
    TW_STATE_STEP = 4,
    TW_STATE_TERMINATED = 8
} TwState;

#define TW_STATE_ANY (TW_STATE_INSTANTIATED | TW_STATE_INITIALIZATION | TW_STATE_STEP | TW_STATE_TERMINATED)

/* Receives each log message, already formatted. */
typedef void (*TwLogFn)(void *env, const char *instance_name, TwStatus status, const char *category,
                        const char *message);

typedef struct {
    const char *name;
    int is_integer;
    int settable_in; /* mask of TwState */
    double start, min, max;
} TwVariableInfo;

typedef struct {
    double values[TW_NUM_VARIABLES]; /* indexed by value reference; integers stored as doubles */
    CtrnnNet net;                    /* decoded from the gene values, kept up to date */
    TwState state;
    double first_step;               /* the first communication step since (re)initialisation; 0 before */
    int logging_on;
    TwLogFn log;
    void *log_env;
    char *instance_name;
} TwInstance;

/* Allocate an instance; NULL (after logging why) if the token does not match this binary. */
TwInstance *tw_instantiate(const char *instance_name, const char *token, TwLogFn log, void *log_env,
                           int logging_on);
void tw_free(TwInstance *inst);

/* Log a message (errors always; other statuses only with logging on). */
void tw_log(const TwInstance *inst, TwStatus status, const char *fmt, ...);

/* TW_OK if the instance is in one of the states of `allowed` (mask), else log and TW_ERROR. */
TwStatus tw_check_state(TwInstance *inst, int allowed, const char *function);

TwStatus tw_reset(TwInstance *inst);
TwStatus tw_setup_experiment(TwInstance *inst, double start_time, const char *function);
TwStatus tw_enter_initialization(TwInstance *inst, const char *function);
TwStatus tw_exit_initialization(TwInstance *inst, const char *function);
TwStatus tw_terminate(TwInstance *inst, const char *function);

/* Get/set n variables; values as doubles. `integer` selects the FMI type the caller used.
 * A set is all-or-nothing: every value is checked before any is stored. */
TwStatus tw_get(TwInstance *inst, const unsigned int vr[], size_t n, double values[], int integer,
                const char *function);
TwStatus tw_set(TwInstance *inst, const unsigned int vr[], size_t n, const double values[], int integer,
                const char *function);

/* The same for integer variables (fmi2Integer and fmi3Int32 are both int); one value at a time. */
TwStatus tw_get_integers(TwInstance *inst, const unsigned int vr[], size_t n, int values[], const char *function);
TwStatus tw_set_integers(TwInstance *inst, const unsigned int vr[], size_t n, const int values[],
                         const char *function);

/* Getter/setter of a type this FMU has no variables of: OK for n = 0, else an unknown-reference error. */
TwStatus tw_no_variables_of_type(TwInstance *inst, const unsigned int vr[], size_t n, const char *type,
                                 const char *function);

/* Advance from t to t + dt with the current slope held. A step within TW_STEP_TOLERANCE of the first
 * one is taken as the first (see tw_do_step). */
TwStatus tw_do_step(TwInstance *inst, double t, double dt, const char *function);

/* Log and return TW_ERROR for a function this FMU does not implement. */
TwStatus tw_unsupported(TwInstance *inst, const char *function);

#endif
