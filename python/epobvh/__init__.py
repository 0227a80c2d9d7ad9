"""EPO-aware BVH builders and metrics: scenes, trees, SAH, exact EPO and traversal counts.

docs/python.md describes the API; the functions release the GIL while the library works.
"""

from ._epobvh import *  # noqa: F401,F403
