# Only the run settings: nothing to run.
title: an empty board
components: {}
run: {t_end: 1}
