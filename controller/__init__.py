"""tailwalker.controller: the CTRNN controller (genome layout, network, output scaling, reference).

The public names are re-exported here so callers can write ``from tailwalker.controller import ...``.
"""
from .genome import GENE_COUNT, GENES, Gene, GenomeError, Network, decode, load_genome, random_genome, save_genome
from .interface import Controller, ControllerInputError, ControllerSettings
from .network import CtrnnDynamics, Integrator, sigmoid
from .outputs import OUTPUT_SPECS, OutputRanges
from .reference import ReferenceController

__all__ = [
    "GENE_COUNT", "GENES", "Gene", "GenomeError", "Network", "decode", "load_genome", "random_genome",
    "save_genome", "Controller", "ControllerInputError", "ControllerSettings", "CtrnnDynamics",
    "Integrator", "sigmoid", "OUTPUT_SPECS", "OutputRanges", "ReferenceController",
]
