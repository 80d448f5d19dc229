"""The trial: one controller and one plant in closed loop on one slope profile (the co-simulation
loop, the trial and its result, what counts as walking). Below the evolution and the studies, above
the model, the controller and the FMUs."""
