/* FMI 3.0 co-simulation wrapper around the FMI-neutral instance (ctrnn_instance.h).
 *
 * fmpy binds every function of fmi3Functions.h, so all are defined; those of capabilities the
 * modelDescription.xml does not declare (model exchange, scheduled execution, clocks, FMU state,
 * derivatives, other variable types) log an error and return fmi3Error. */
#include <stdlib.h>

#include "fmi3Functions.h"
#include "ctrnn_instance.h"

typedef struct {
    fmi3LogMessageCallback logger;
    fmi3InstanceEnvironment environment;
} Fmi3Env;

static void fmi3_log(void *env, const char *instance_name, TwStatus status, const char *category,
                     const char *message) {
    const Fmi3Env *e = env;
    (void)instance_name;
    if (e && e->logger) e->logger(e->environment, (fmi3Status)status, category, message);
}

#define INSTANCE(c)                       \
    TwInstance *inst = (TwInstance *)(c); \
    if (!inst) return fmi3Error

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    INSTANCE(instance);
    (void)nCategories;
    (void)categories;
    inst->logging_on = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath;
    (void)visible;
    (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    Fmi3Env *env = calloc(1, sizeof *env);
    if (!env) return NULL;
    env->logger = logMessage;
    env->environment = instanceEnvironment;
    if (eventModeUsed) {
        fmi3_log(env, instanceName, TW_ERROR, "logStatusError",
                 "fmi3InstantiateCoSimulation: eventModeUsed is not supported (hasEventMode = false)");
        free(env);
        return NULL;
    }
    TwInstance *inst = tw_instantiate(instanceName, instantiationToken, fmi3_log, env, loggingOn);
    if (!inst) free(env);
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instantiationToken;
    (void)resourcePath;
    (void)visible;
    (void)loggingOn;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "fmi3InstantiateModelExchange: this FMU supports co-simulation only");
    (void)instanceName;
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible,
                                               fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)clockUpdate;
    (void)lockPreemption;
    (void)unlockPreemption;
    return fmi3InstantiateModelExchange(instanceName, instantiationToken, resourcePath, visible, loggingOn,
                                        instanceEnvironment, logMessage);
}

void fmi3FreeInstance(fmi3Instance instance) {
    TwInstance *inst = instance;
    if (!inst) return;
    free(inst->log_env);
    tw_free(inst);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    INSTANCE(instance);
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    if (tw_setup_experiment(inst, startTime, "fmi3EnterInitializationMode") != TW_OK) return fmi3Error;
    return (fmi3Status)tw_enter_initialization(inst, "fmi3EnterInitializationMode");
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    INSTANCE(instance);
    return (fmi3Status)tw_exit_initialization(inst, "fmi3ExitInitializationMode");
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    INSTANCE(instance);
    return (fmi3Status)tw_terminate(inst, "fmi3Terminate");
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    INSTANCE(instance);
    return (fmi3Status)tw_reset(inst);
}

/* nValues must equal nValueReferences: the FMU has scalar variables only. */
static TwStatus check_sizes(TwInstance *inst, size_t nvr, size_t nValues, const char *function) {
    if (nvr == nValues) return TW_OK;
    tw_log(inst, TW_ERROR, "%s: %zu values for %zu value references (all variables are scalars)", function,
           nValues, nvr);
    return TW_ERROR;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, fmi3Float64 values[], size_t nValues) {
    INSTANCE(instance);
    if (check_sizes(inst, nValueReferences, nValues, "fmi3GetFloat64") != TW_OK) return fmi3Error;
    return (fmi3Status)tw_get(inst, valueReferences, nValueReferences, values, 0, "fmi3GetFloat64");
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                          size_t nValueReferences, const fmi3Float64 values[], size_t nValues) {
    INSTANCE(instance);
    if (check_sizes(inst, nValueReferences, nValues, "fmi3SetFloat64") != TW_OK) return fmi3Error;
    return (fmi3Status)tw_set(inst, valueReferences, nValueReferences, values, 0, "fmi3SetFloat64");
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Int32 values[], size_t nValues) {
    INSTANCE(instance);
    if (check_sizes(inst, nValueReferences, nValues, "fmi3GetInt32") != TW_OK) return fmi3Error;
    return (fmi3Status)tw_get_integers(inst, valueReferences, nValueReferences, values, "fmi3GetInt32");
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Int32 values[], size_t nValues) {
    INSTANCE(instance);
    if (check_sizes(inst, nValueReferences, nValues, "fmi3SetInt32") != TW_OK) return fmi3Error;
    return (fmi3Status)tw_set_integers(inst, valueReferences, nValueReferences, values, "fmi3SetInt32");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    INSTANCE(instance);
    (void)noSetFMUStatePriorToCurrentPoint;
    TwStatus status = tw_do_step(inst, currentCommunicationPoint, communicationStepSize, "fmi3DoStep");
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime) *lastSuccessfulTime = inst->values[TW_VR_TIME];
    return (fmi3Status)status;
}

/* Getters and setters of variable types this FMU has none of. */
#define NO_VARIABLES(name, type, ...)                                                              \
    fmi3Status name(fmi3Instance instance, const fmi3ValueReference valueReferences[],             \
                    size_t nValueReferences, __VA_ARGS__) {                                        \
        INSTANCE(instance);                                                                        \
        return (fmi3Status)tw_no_variables_of_type(inst, valueReferences, nValueReferences, type, #name); \
    }

NO_VARIABLES(fmi3GetFloat32, "Float32", fmi3Float32 values[], size_t nValues)
NO_VARIABLES(fmi3GetInt8, "Int8", fmi3Int8 values[], size_t nValues)
NO_VARIABLES(fmi3GetUInt8, "UInt8", fmi3UInt8 values[], size_t nValues)
NO_VARIABLES(fmi3GetInt16, "Int16", fmi3Int16 values[], size_t nValues)
NO_VARIABLES(fmi3GetUInt16, "UInt16", fmi3UInt16 values[], size_t nValues)
NO_VARIABLES(fmi3GetUInt32, "UInt32", fmi3UInt32 values[], size_t nValues)
NO_VARIABLES(fmi3GetInt64, "Int64", fmi3Int64 values[], size_t nValues)
NO_VARIABLES(fmi3GetUInt64, "UInt64", fmi3UInt64 values[], size_t nValues)
NO_VARIABLES(fmi3GetBoolean, "Boolean", fmi3Boolean values[], size_t nValues)
NO_VARIABLES(fmi3GetString, "String", fmi3String values[], size_t nValues)
NO_VARIABLES(fmi3GetBinary, "Binary", size_t valueSizes[], fmi3Binary values[], size_t nValues)
NO_VARIABLES(fmi3GetClock, "Clock", fmi3Clock values[])
NO_VARIABLES(fmi3SetFloat32, "Float32", const fmi3Float32 values[], size_t nValues)
NO_VARIABLES(fmi3SetInt8, "Int8", const fmi3Int8 values[], size_t nValues)
NO_VARIABLES(fmi3SetUInt8, "UInt8", const fmi3UInt8 values[], size_t nValues)
NO_VARIABLES(fmi3SetInt16, "Int16", const fmi3Int16 values[], size_t nValues)
NO_VARIABLES(fmi3SetUInt16, "UInt16", const fmi3UInt16 values[], size_t nValues)
NO_VARIABLES(fmi3SetUInt32, "UInt32", const fmi3UInt32 values[], size_t nValues)
NO_VARIABLES(fmi3SetInt64, "Int64", const fmi3Int64 values[], size_t nValues)
NO_VARIABLES(fmi3SetUInt64, "UInt64", const fmi3UInt64 values[], size_t nValues)
NO_VARIABLES(fmi3SetBoolean, "Boolean", const fmi3Boolean values[], size_t nValues)
NO_VARIABLES(fmi3SetString, "String", const fmi3String values[], size_t nValues)
NO_VARIABLES(fmi3SetBinary, "Binary", const size_t valueSizes[], const fmi3Binary values[], size_t nValues)
NO_VARIABLES(fmi3SetClock, "Clock", const fmi3Clock values[])
NO_VARIABLES(fmi3GetIntervalDecimal, "Clock", fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
NO_VARIABLES(fmi3GetIntervalFraction, "Clock", fmi3UInt64 counters[], fmi3UInt64 resolutions[],
             fmi3IntervalQualifier qualifiers[])
NO_VARIABLES(fmi3GetShiftDecimal, "Clock", fmi3Float64 shifts[])
NO_VARIABLES(fmi3GetShiftFraction, "Clock", fmi3UInt64 counters[], fmi3UInt64 resolutions[])
NO_VARIABLES(fmi3SetIntervalDecimal, "Clock", const fmi3Float64 intervals[])
NO_VARIABLES(fmi3SetIntervalFraction, "Clock", const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NO_VARIABLES(fmi3SetShiftDecimal, "Clock", const fmi3Float64 shifts[])
NO_VARIABLES(fmi3SetShiftFraction, "Clock", const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])

/* Functions of capabilities the modelDescription.xml does not declare. */
#define UNSUPPORTED_BODY(name)                          \
    {                                                   \
        INSTANCE(instance);                             \
        return (fmi3Status)tw_unsupported(inst, #name); \
    }
#define UNSUPPORTED(name, ...) fmi3Status name(fmi3Instance instance, __VA_ARGS__) UNSUPPORTED_BODY(name)
#define UNSUPPORTED_NO_ARGS(name) fmi3Status name(fmi3Instance instance) UNSUPPORTED_BODY(name)

UNSUPPORTED_NO_ARGS(fmi3EnterEventMode)
UNSUPPORTED_NO_ARGS(fmi3EnterStepMode)
UNSUPPORTED_NO_ARGS(fmi3EnterConfigurationMode)
UNSUPPORTED_NO_ARGS(fmi3ExitConfigurationMode)
UNSUPPORTED_NO_ARGS(fmi3EvaluateDiscreteStates)
UNSUPPORTED_NO_ARGS(fmi3EnterContinuousTimeMode)
UNSUPPORTED(fmi3GetNumberOfVariableDependencies, fmi3ValueReference valueReference, size_t *nDependencies)
UNSUPPORTED(fmi3GetVariableDependencies, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
            fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
            fmi3DependencyKind dependencyKinds[], size_t nDependencies)
UNSUPPORTED(fmi3GetFMUState, fmi3FMUState *FMUState)
UNSUPPORTED(fmi3SetFMUState, fmi3FMUState FMUState)
UNSUPPORTED(fmi3FreeFMUState, fmi3FMUState *FMUState)
UNSUPPORTED(fmi3SerializedFMUStateSize, fmi3FMUState FMUState, size_t *size)
UNSUPPORTED(fmi3SerializeFMUState, fmi3FMUState FMUState, fmi3Byte serializedState[], size_t size)
UNSUPPORTED(fmi3DeserializeFMUState, const fmi3Byte serializedState[], size_t size, fmi3FMUState *FMUState)
UNSUPPORTED(fmi3GetDirectionalDerivative, const fmi3ValueReference unknowns[], size_t nUnknowns,
            const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
            fmi3Float64 sensitivity[], size_t nSensitivity)
UNSUPPORTED(fmi3GetAdjointDerivative, const fmi3ValueReference unknowns[], size_t nUnknowns,
            const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
            fmi3Float64 sensitivity[], size_t nSensitivity)
UNSUPPORTED(fmi3UpdateDiscreteStates, fmi3Boolean *discreteStatesNeedUpdate, fmi3Boolean *terminateSimulation,
            fmi3Boolean *nominalsOfContinuousStatesChanged, fmi3Boolean *valuesOfContinuousStatesChanged,
            fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
UNSUPPORTED(fmi3CompletedIntegratorStep, fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *enterEventMode,
            fmi3Boolean *terminateSimulation)
UNSUPPORTED(fmi3SetTime, fmi3Float64 time)
UNSUPPORTED(fmi3SetContinuousStates, const fmi3Float64 continuousStates[], size_t nContinuousStates)
UNSUPPORTED(fmi3GetContinuousStateDerivatives, fmi3Float64 derivatives[], size_t nContinuousStates)
UNSUPPORTED(fmi3GetEventIndicators, fmi3Float64 eventIndicators[], size_t nEventIndicators)
UNSUPPORTED(fmi3GetContinuousStates, fmi3Float64 continuousStates[], size_t nContinuousStates)
UNSUPPORTED(fmi3GetNominalsOfContinuousStates, fmi3Float64 nominals[], size_t nContinuousStates)
UNSUPPORTED(fmi3GetNumberOfEventIndicators, size_t *nEventIndicators)
UNSUPPORTED(fmi3GetNumberOfContinuousStates, size_t *nContinuousStates)
UNSUPPORTED(fmi3GetOutputDerivatives, const fmi3ValueReference valueReferences[], size_t nValueReferences,
            const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues)
UNSUPPORTED(fmi3ActivateModelPartition, fmi3ValueReference clockReference, fmi3Float64 activationTime)
