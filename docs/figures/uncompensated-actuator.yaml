patch: fig4-uncompensated-actuator
title: Figure 4 with the uncompensated ram (φ = 2)
description: The baseline with the mod, as one patch for `patchboard compare`.
base: ../../patches/fig4-baseline.yaml
mods: [../../patches/mods/uncompensated-actuator.yaml]
