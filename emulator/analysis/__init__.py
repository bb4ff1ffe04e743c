"""Static analyses of a traced program: proved ranges (:mod:`.static_ranges`) and the
round-off bound of a format against float64 (:mod:`.roundoff`)."""
