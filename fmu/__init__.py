"""tailwalker.fmu"""
