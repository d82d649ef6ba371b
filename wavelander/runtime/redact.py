"""Credentials never leave the process: user info (`user:secret@`) is cut from every URI before it is written to
a run file, logged to MLflow or shown in an error line."""

from __future__ import annotations

import dataclasses
import re

from wavelander.config.root import RootConfig

USERINFO = re.compile(r"(?P<scheme>\b[A-Za-z][A-Za-z0-9+.-]*\\?://)[^/\s'\"]*@")
"""scheme://user:password@ in any text, to the authority's last '@' (a password may hold a raw '@'), also as
Hydra writes an override value back (`http\\://user\\:password@host`)."""
HIDDEN = "***"
"""What replaces the user info."""


def redact(text: str) -> str:
    """text with the user info of every URI in it replaced by HIDDEN."""
    return USERINFO.sub(rf"\g<scheme>{HIDDEN}@", text)


def strip_userinfo(uri: str) -> str:
    """uri without its user info, e.g. to name the same store whether or not the credentials are in it."""
    return USERINFO.sub(r"\g<scheme>", uri)


def has_userinfo(uri: str) -> bool:
    """Whether uri carries user info (credentials)."""
    return USERINFO.search(uri) is not None


def redact_config(config: RootConfig) -> RootConfig:
    """The config as it is recorded: tracking.uri without its user info."""
    uri = config.tracking.uri
    if not uri:
        return config
    return dataclasses.replace(config, tracking=dataclasses.replace(config.tracking, uri=redact(uri)))
