<?xml sion=
