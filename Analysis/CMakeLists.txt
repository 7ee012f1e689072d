# Analysis filters (side statistics, Aboav-Weaire, Lewis, von Neumann, scaling state) arrive with
# their own issue; nothing is built here yet.
