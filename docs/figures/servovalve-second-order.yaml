patch: fig4-servovalve-second-order
title: Figure 4 with the second-order spool (ω = 100 rad/s, ζ = 1)
description: The baseline with the mod, as one patch for `patchboard compare`.
base: ../../patches/fig4-baseline.yaml
mods: [../../patches/mods/servovalve-second-order.yaml]
