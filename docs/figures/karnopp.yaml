patch: fig4-karnopp
title: Figure 4 with Karnopp's stick (θ̇ held at zero in eq. 9's stick band)
description: The baseline with patches/mods/karnopp-friction.yaml, as one patch for `patchboard compare`.
base: ../../patches/fig4-baseline.yaml
mods: [../../patches/mods/karnopp-friction.yaml]
