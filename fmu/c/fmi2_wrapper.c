/* FMI 2.0 co-simulation wrapper around the FMI-neutral instance (ctrnn_instance.h). */
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "ctrnn_instance.h"

/* The importer's callbacks, copied at instantiation (log_env of the instance). */
typedef struct {
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment environment;
} Fmi2Env;

/* fmi2CallbackLogger takes a printf format: pass the message with '%' escaped. */
static void fmi2_log(void *env, const char *instance_name, TwStatus status, const char *category,
                     const char *message) {
    const Fmi2Env *e = env;
    if (!e || !e->logger) return;
    char escaped[2048];
    size_t j = 0;
    for (size_t i = 0; message[i] && j + 2 < sizeof escaped; i++) {
        if (message[i] == '%') escaped[j++] = '%';
        escaped[j++] = message[i];
    }
    escaped[j] = '\0';
    e->logger(e->environment, instance_name, (fmi2Status)status, category, escaped);
}

#define INSTANCE(c)                     \
    TwInstance *inst = (TwInstance *)(c); \
    if (!inst) return fmi2Error

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    INSTANCE(c);
    (void)nCategories;
    (void)categories;
    inst->logging_on = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)fmuResourceLocation;
    (void)visible;
    Fmi2Env *env = calloc(1, sizeof *env);
    if (!env) return NULL;
    if (functions) {
        env->logger = functions->logger;
        env->environment = functions->componentEnvironment;
    }
    if (fmuType != fmi2CoSimulation) {
        fmi2_log(env, instanceName ? instanceName : "", TW_ERROR, "logStatusError",
                 "fmi2Instantiate: this FMU supports co-simulation only (fmuType must be fmi2CoSimulation)");
        free(env);
        return NULL;
    }
    TwInstance *inst = tw_instantiate(instanceName, fmuGUID, fmi2_log, env, loggingOn);
    if (!inst) free(env);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    TwInstance *inst = c;
    if (!inst) return;
    free(inst->log_env);
    tw_free(inst);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    INSTANCE(c);
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    return (fmi2Status)tw_setup_experiment(inst, startTime, "fmi2SetupExperiment");
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    INSTANCE(c);
    return (fmi2Status)tw_enter_initialization(inst, "fmi2EnterInitializationMode");
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    INSTANCE(c);
    return (fmi2Status)tw_exit_initialization(inst, "fmi2ExitInitializationMode");
}

fmi2Status fmi2Terminate(fmi2Component c) {
    INSTANCE(c);
    return (fmi2Status)tw_terminate(inst, "fmi2Terminate");
}

fmi2Status fmi2Reset(fmi2Component c) {
    INSTANCE(c);
    return (fmi2Status)tw_reset(inst);
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    INSTANCE(c);
    return (fmi2Status)tw_get(inst, vr, nvr, value, 0, "fmi2GetReal");
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    INSTANCE(c);
    return (fmi2Status)tw_get_integers(inst, vr, nvr, value, "fmi2GetInteger");
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    INSTANCE(c);
    (void)value;
    return (fmi2Status)tw_no_variables_of_type(inst, vr, nvr, "Boolean", "fmi2GetBoolean");
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    INSTANCE(c);
    (void)value;
    return (fmi2Status)tw_no_variables_of_type(inst, vr, nvr, "String", "fmi2GetString");
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    INSTANCE(c);
    return (fmi2Status)tw_set(inst, vr, nvr, value, 0, "fmi2SetReal");
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    INSTANCE(c);
    return (fmi2Status)tw_set_integers(inst, vr, nvr, value, "fmi2SetInteger");
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    INSTANCE(c);
    (void)value;
    return (fmi2Status)tw_no_variables_of_type(inst, vr, nvr, "Boolean", "fmi2SetBoolean");
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    INSTANCE(c);
    (void)value;
    return (fmi2Status)tw_no_variables_of_type(inst, vr, nvr, "String", "fmi2SetString");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    INSTANCE(c);
    (void)noSetFMUStatePriorToCurrentPoint;
    return (fmi2Status)tw_do_step(inst, currentCommunicationPoint, communicationStepSize, "fmi2DoStep");
}

/* Functions of capabilities the modelDescription.xml does not declare. */
#define UNSUPPORTED(name, ...)                                      \
    fmi2Status name(fmi2Component c, __VA_ARGS__) {                 \
        INSTANCE(c);                                                \
        return (fmi2Status)tw_unsupported(inst, #name);             \
    }

UNSUPPORTED(fmi2GetFMUstate, fmi2FMUstate *FMUstate)
UNSUPPORTED(fmi2SetFMUstate, fmi2FMUstate FMUstate)
UNSUPPORTED(fmi2FreeFMUstate, fmi2FMUstate *FMUstate)
UNSUPPORTED(fmi2SerializedFMUstateSize, fmi2FMUstate FMUstate, size_t *size)
UNSUPPORTED(fmi2SerializeFMUstate, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size)
UNSUPPORTED(fmi2DeSerializeFMUstate, const fmi2Byte serializedState[], size_t size, fmi2FMUstate *FMUstate)
UNSUPPORTED(fmi2GetDirectionalDerivative, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
            const fmi2ValueReference vKnown_ref[], size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
UNSUPPORTED(fmi2SetRealInputDerivatives, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[],
            const fmi2Real value[])
UNSUPPORTED(fmi2GetRealOutputDerivatives, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer order[],
            fmi2Real value[])
UNSUPPORTED(fmi2GetStatus, const fmi2StatusKind s, fmi2Status *value)
UNSUPPORTED(fmi2GetRealStatus, const fmi2StatusKind s, fmi2Real *value)
UNSUPPORTED(fmi2GetIntegerStatus, const fmi2StatusKind s, fmi2Integer *value)
UNSUPPORTED(fmi2GetBooleanStatus, const fmi2StatusKind s, fmi2Boolean *value)
UNSUPPORTED(fmi2GetStringStatus, const fmi2StatusKind s, fmi2String *value)

fmi2Status fmi2CancelStep(fmi2Component c) {
    INSTANCE(c);
    return (fmi2Status)tw_unsupported(inst, "fmi2CancelStep");
}
