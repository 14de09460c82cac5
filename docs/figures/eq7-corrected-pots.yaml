patch: eq7-corrected-pots
title: eq. 7 as written, pots 10 and 11 corrected
description: The baseline with patches/mods/eq7-as-written.yaml, as one patch for `patchboard compare`.
base: ../../patches/fig4-baseline.yaml
mods: [../../patches/mods/eq7-as-written.yaml]
