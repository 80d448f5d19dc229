"""tailwalker.studies"""
