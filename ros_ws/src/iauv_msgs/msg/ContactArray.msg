# Every active contact at one instant (topic ground_truth/contacts).
std_msgs/Header header
Contact[] contacts
