mod: valve_dead_band
title: "Valve dead band: the spool's overlap differs from db = 0.05"
physics: "the spool laps its ports by more or less than Table I's dead band, so small errors move no oil"
description: The main-stage spool laps the ports by more or less than Table I's dead band, so small errors move no oil.
inputs:
  vdb_db: {default: 0.05, range: [0, 0.3], neutral: 0.05, symbol: db, unit: "fraction of z_max", description: "dead band, fraction of z_max"}
set:
  pot6: {scale: vdb_db/db}
  pot7: {scale: vdb_db/db}
