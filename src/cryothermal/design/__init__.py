"""Design: from a mission to the lightest (or smallest) plant that flies it at its depth."""
