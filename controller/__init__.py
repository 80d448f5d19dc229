"""tailwalker.controller"""
