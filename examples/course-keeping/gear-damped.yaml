patch: course-keeping-gear-damped
title: Course keeping (c) — the Figure 10 damped gear (a33 = 0.12) in the loop
base: gear.yaml
mods: [../../patches/mods/fig10-viscous-damping.yaml]
