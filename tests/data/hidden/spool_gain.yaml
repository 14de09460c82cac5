mod: spool_gain
title: "Outside the catalogue: the pilot stage moves the spool at half the rate K4 says (pot 4 at half its setting)"
set:
  pot4: {setting: 0.075}
