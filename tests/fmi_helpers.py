"""An FMI 2.0 co-simulation FMU instantiated and initialised through fmpy, for tests that step it by hand."""
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def started_slave(path, name="fmu"):
    """(slave in step mode at t = 0, value reference by variable name)."""
    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)), modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}
