"""Services as every node of the suite serves them: a deep request queue, and answers
that leave one at a time, so a burst of requests is answered in full."""
from __future__ import annotations

import threading

from rclpy.qos import QoSProfile

#: Requests each service queues (reliable, keep last): far beyond the bursts the tests
#: make (200 requests from one client, 20 clients at once). rclpy's default is 10: a
#: burst beyond it lost every request past the tenth without an answer.
SERVICE_QUEUE_DEPTH = 1000


def one_sender(service) -> None:
    """Make the answers of ``service`` leave one at a time. A multi-threaded executor's
    threads compute concurrently and each sends its own answer, but rcl_send_response is
    not thread-safe for one service: under 100 concurrent calls, answers went missing
    (about 1 run in 10)."""
    send, lock = service.send_response, threading.Lock()

    def send_one(response, header):
        with lock:
            send(response, header)
    service.send_response = send_one


def serve(node, srv_type, name: str, callback, callback_group=None):
    """``node.create_service`` with the suite's policy: SERVICE_QUEUE_DEPTH requests
    queued and answers sent one at a time. Returns the service."""
    service = node.create_service(srv_type, name, callback,
                                  qos_profile=QoSProfile(depth=SERVICE_QUEUE_DEPTH),
                                  callback_group=callback_group)
    one_sender(service)
    return service
