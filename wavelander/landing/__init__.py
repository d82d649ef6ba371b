"""The landing interface: pad attitude, the policy's observation, touchdown metrics and exported policies."""
