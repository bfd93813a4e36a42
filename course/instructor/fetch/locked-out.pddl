; No door leads into the vault: the key cannot be fetched, so there is no plan.
(define (problem locked-out) (:domain fetch)
  (:objects hall vault - room key - item)
  (:init (robot-at hall) (hand-empty) (at key vault) (door vault hall))
  (:goal (and (at key hall))))
