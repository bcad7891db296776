"""The binary wire protocol: schema, codec, C header generator, spec and golden vectors.

Typed message classes are attributes of this package by their CamelCase names
(`protocol.Telemetry`, `protocol.ParamSet`, ...); `protocol.schema` holds the definitions.
"""
from protocol.codec import (
    CLASS_BY_NAME, MESSAGE_CLASSES, DecodeError, EncodeError, Packet, StreamDecoder, class_name,
    as_f32, crc16, decode_frame, encode, encode_frame,
)
from protocol.schema import (
    ENUM_BY_NAME, MESSAGE_BY_ID, MESSAGE_BY_NAME, PARAM_BY_NAME, PARAMS, PROTOCOL_VERSION,
    SCHEMA_HASH,
)

globals().update({cls.__name__: cls for cls in MESSAGE_CLASSES.values()})


def enum_value(enum_name: str, member: str) -> int:
    """`enum_value("Command", "ESTOP")` -> 3."""
    return ENUM_BY_NAME[enum_name].value(member)


__all__ = [
    "CLASS_BY_NAME", "MESSAGE_CLASSES", "DecodeError", "EncodeError", "Packet", "StreamDecoder",
    "as_f32", "class_name", "crc16", "decode_frame", "encode", "encode_frame", "ENUM_BY_NAME",
    "MESSAGE_BY_ID", "MESSAGE_BY_NAME", "PARAM_BY_NAME", "PARAMS", "PROTOCOL_VERSION",
    "SCHEMA_HASH", "enum_value",
] + [cls.__name__ for cls in MESSAGE_CLASSES.values()]
