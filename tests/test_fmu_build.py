"""The FMU binary on its own: a C host loads it with dlopen and steps it without Python (tailwalker.fmu.build)."""
import math
import subprocess
import sys
import zipfile

import numpy as np
import pytest

from tailwalker.controller import ReferenceController, random_genome
from tailwalker.fmu.build import find_compiler, platform_folder
from tailwalker.fmu.cache import cached_fmu
from tailwalker.fmu.export import binary_path
from tailwalker.fmu.sources import fmi_header_dir

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="host program uses dlopen on Linux")

HOST_SOURCE = r"""
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %d] ", name, status);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

#define LOAD(type, name) type *name = (type *)dlsym(lib, #name); if (!name) { puts("missing " #name); return 3; }
#define CHECK(call) if ((call) != fmi2OK) { printf("failed: %s\n", #call); return 4; }

/* usage: host LIBRARY GUID SLOPE_VR GENE_VR F_VR STEPS DT gene1 ... gene24 */
int main(int argc, char **argv) {
    if (argc != 8 + 24) { puts("bad arguments"); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { printf("dlopen: %s\n", dlerror()); return 3; }
    LOAD(fmi2InstantiateTYPE, fmi2Instantiate)
    LOAD(fmi2SetupExperimentTYPE, fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode)
    LOAD(fmi2SetRealTYPE, fmi2SetReal)
    LOAD(fmi2GetRealTYPE, fmi2GetReal)
    LOAD(fmi2DoStepTYPE, fmi2DoStep)
    LOAD(fmi2TerminateTYPE, fmi2Terminate)
    LOAD(fmi2FreeInstanceTYPE, fmi2FreeInstance)
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("host", fmi2CoSimulation, argv[2], "", &callbacks, fmi2False, fmi2False);
    if (!c) { puts("instantiate failed"); return 4; }
    fmi2ValueReference slope_vr = atoi(argv[3]), gene_vr = atoi(argv[4]), f_vr = atoi(argv[5]);
    int steps = atoi(argv[6]);
    double dt = atof(argv[7]);
    for (int i = 0; i < 24; i++) {
        fmi2ValueReference vr = gene_vr + i;
        double g = atof(argv[8 + i]);
        CHECK(fmi2SetReal(c, &vr, 1, &g))
    }
    CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0))
    CHECK(fmi2EnterInitializationMode(c))
    CHECK(fmi2ExitInitializationMode(c))
    fmi2ValueReference out_vr[4] = {f_vr, f_vr + 1, f_vr + 2, f_vr + 3};
    double out[4], t = 0.0;
    for (int n = 0; n < steps; n++) {
        double slope = (n * dt < 1.0) ? 0.0 : 0.06981317007977318; /* 0 then 4 degrees */
        CHECK(fmi2SetReal(c, &slope_vr, 1, &slope))
        CHECK(fmi2DoStep(c, t, dt, fmi2True))
        t += dt;
        CHECK(fmi2GetReal(c, out_vr, 4, out))
        printf("%.17g %.17g %.17g %.17g\n", out[0], out[1], out[2], out[3]);
    }
    double bad = NAN;
    if (fmi2SetReal(c, &slope_vr, 1, &bad) != fmi2Error) { puts("NaN slope accepted"); return 5; }
    CHECK(fmi2Terminate(c))
    fmi2FreeInstance(c);
    return 0;
}
"""


def test_c_host_steps_the_binary_and_matches_reference(tmp_path):
    import fmpy

    fmu = cached_fmu(2)
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    with zipfile.ZipFile(fmu) as zf:
        zf.extract(binary_path(2), tmp_path)
    library = tmp_path / binary_path(2)
    assert platform_folder(2) in str(library)
    host = tmp_path / "host"
    (tmp_path / "host.c").write_text(HOST_SOURCE)
    subprocess.run([find_compiler(), "-O1", f"-I{fmi_header_dir()}", str(tmp_path / "host.c"), "-o", str(host),
                    "-ldl", "-lm"], check=True, capture_output=True)

    genes = random_genome(np.random.default_rng(21))
    steps, dt = 200, 0.01
    result = subprocess.run(
        [str(host), str(library), md.guid, str(vr["slope"]), str(vr["gene[1]"]), str(vr["f"]), str(steps),
         repr(dt), *map(repr, genes)],
        capture_output=True, text=True, timeout=30)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "slope = nan is not a finite number" in result.stderr  # logged through the callback
    host_rows = np.array([[float(x) for x in line.split()] for line in result.stdout.splitlines()])

    ref = ReferenceController()
    ref.reset(genes)
    ref_rows = np.array([ref.step(0.0 if n * dt < 1.0 else math.radians(4), dt) for n in range(steps)])
    assert host_rows.shape == (steps, 4)
    assert np.abs(host_rows - ref_rows).max() <= 1e-12


def test_wrong_token_is_refused_with_a_message(tmp_path):
    """Instantiating with another modelDescription's GUID returns NULL and logs why (no crash)."""
    from fmpy.fmi2 import FMU2Slave

    import fmpy

    fmu = cached_fmu(2)
    unzipped = fmpy.extract(str(fmu), str(tmp_path / "x"))
    slave = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped,
                      modelIdentifier="tailwalker_ctrnn")
    with pytest.raises(Exception, match="instantiate"):
        slave.instantiate()
    slave.freeLibrary()
