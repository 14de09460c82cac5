patch: eq7-pots-as-sent
title: eq. 7 as written, pots 10 and 11 as communicated
description: The program as communicated with patches/mods/eq7-as-written.yaml, as one patch for `patchboard compare`.
base: ../../patches/fig4-as-communicated.yaml
mods: [../../patches/mods/eq7-as-written.yaml]
