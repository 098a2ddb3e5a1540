"""``hexadyn reproduce``: the report of the papers' experiments, one module per section
(:mod:`.document` assembles them)."""
