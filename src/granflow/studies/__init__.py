"""Studies built on the solvers: questions asked of the models, above them in the layers.

* :mod:`.mechanism` -- the liquid-gas study: what the GITT Bagnold mu is made of (docs/liquid_gas.md §1);
* :mod:`.reconstructions` -- the liquid-gas study: the readings of the GITT equations the printed paper
  leaves open, each one's Bagnold mu(phi) (docs/liquid_gas.md §2).
"""
