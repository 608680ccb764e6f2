"""Constitutive laws: one module per law (its parameter block and pointwise functions), the material table
that holds their parameters, the one dispatch on the model id, the failure criteria and the constitutive
update step of the time loop."""
