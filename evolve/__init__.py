"""tailwalker.evolve"""
