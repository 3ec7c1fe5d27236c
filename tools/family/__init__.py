# SPDX-License-Identifier: Apache-2.0
"""The module family's generator in parts (tools/gen_family.py runs it).

description: the description's YAML and what it declares (module types,
friction profiles); members: one member's bench data, refused if infeasible;
render: a member's bench file, and which files the generator wrote.
"""
