"""tailwalker.model"""
